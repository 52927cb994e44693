//! Self-contained HTML pages of the studies (no external resources: figures inline as SVG,
//! style and the error catcher inline), in the style of the run reports (`gw-report`).

use std::fmt::Write as _;

/// The page style (the run reports' style sheet).
pub const STYLE: &str = "body{font-family:sans-serif;margin:0 auto;max-width:1440px;padding:0 16px 40px;color:#222}\
h1{font-size:1.6em}h2{border-bottom:1px solid #ccc;padding-bottom:4px;margin-top:1.8em}\
table{border-collapse:collapse;font-size:14px;margin:6px 0}td,th{border:1px solid #ddd;padding:3px 8px;text-align:left;vertical-align:top}\
th{background:#f3f3f3}td.n{text-align:right;font-variant-numeric:tabular-nums}\
.fig{margin:14px 0}.fig svg{width:100%;height:auto;border:1px solid #eee}\
nav a{margin-right:12px}.bad{color:#c8141e;font-weight:bold}.ok{color:#006b3c}#js-errors{color:#c8141e;white-space:pre-wrap}\
details{margin:6px 0}pre{background:#f7f7f7;padding:8px;overflow:auto;max-height:480px;font-size:12px}";

/// Records JavaScript errors into the page (visible, and testable with a headless browser's
/// `--dump-dom`): the same catcher as the run reports.
pub const ERROR_CATCHER: &str =
    "<script>window.onerror=function(m,s,l,c){var d=document.getElementById('js-errors');\
var t='JavaScript error: '+m+' (line '+l+':'+c+')\\n';if(d){d.textContent+=t;}\
document.documentElement.setAttribute('data-js-error',String(m));return false;};</script>";

/// Marks the page as loaded (`data-ready="1"` on the root element) once its script ran.
const READY: &str = "<script>document.documentElement.setAttribute('data-ready','1');</script>";

/// HTML-escapes text.
pub fn esc(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

/// A page being built.
pub struct Page {
    title: String,
    nav: Vec<(String, String)>,
    body: String,
}

/// A table cell: text or a right-aligned number.
pub enum Cell {
    /// Text (escaped).
    T(String),
    /// Number (already formatted), right-aligned.
    N(String),
    /// Raw HTML.
    Html(String),
}

impl Page {
    /// A page titled `title`.
    pub fn new(title: &str) -> Page {
        Page {
            title: title.into(),
            nav: Vec::new(),
            body: String::new(),
        }
    }

    /// A section heading (listed in the navigation).
    pub fn h2(&mut self, id: &str, text: &str) -> &mut Self {
        self.nav.push((id.into(), text.into()));
        let _ = writeln!(self.body, "<h2 id=\"{}\">{}</h2>", esc(id), esc(text));
        self
    }

    /// A paragraph of text.
    pub fn p(&mut self, text: &str) -> &mut Self {
        let _ = writeln!(self.body, "<p>{}</p>", esc(text));
        self
    }

    /// Raw HTML.
    pub fn raw(&mut self, html: &str) -> &mut Self {
        self.body.push_str(html);
        self
    }

    /// A table.
    pub fn table(&mut self, header: &[&str], rows: &[Vec<Cell>]) -> &mut Self {
        self.body.push_str("<table><tr>");
        for h in header {
            let _ = write!(self.body, "<th>{}</th>", esc(h));
        }
        self.body.push_str("</tr>\n");
        for r in rows {
            self.body.push_str("<tr>");
            for c in r {
                match c {
                    Cell::T(t) => {
                        let _ = write!(self.body, "<td>{}</td>", esc(t));
                    }
                    Cell::N(t) => {
                        let _ = write!(self.body, "<td class=\"n\">{}</td>", esc(t));
                    }
                    Cell::Html(t) => {
                        let _ = write!(self.body, "<td>{t}</td>");
                    }
                }
            }
            self.body.push_str("</tr>\n");
        }
        self.body.push_str("</table>\n");
        self
    }

    /// An inline SVG figure.
    pub fn figure(&mut self, svg: &str) -> &mut Self {
        // the SVG document's XML declaration is not allowed inside HTML
        let s = svg.find("<svg").map_or(svg, |i| &svg[i..]);
        let _ = writeln!(self.body, "<div class=\"fig\">{s}</div>");
        self
    }

    /// The finished document.
    pub fn finish(&self) -> String {
        let mut h = String::new();
        let _ = write!(
            h,
            "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">\
<meta name=\"viewport\" content=\"width=device-width,initial-scale=1\">\
<title>{t}</title>{ERROR_CATCHER}<style>{STYLE}</style></head><body>\n<h1>{t}</h1><div id=\"js-errors\"></div>\n<nav>",
            t = esc(&self.title)
        );
        for (id, text) in &self.nav {
            let _ = write!(h, "<a href=\"#{}\">{}</a>", esc(id), esc(text));
        }
        h.push_str("</nav>\n");
        h.push_str(&self.body);
        h.push_str(READY);
        h.push_str("\n</body></html>\n");
        h
    }
}
