//! Fan-out to several sinks.

use crate::{ChannelInfo, RecordError, Sink};

/// Forwards every call to each of its sinks, in order.
///
/// Every sink gets every call even when an earlier one fails; the first error is returned.
/// Borrowed sinks work too: `MultiSink(vec![Box::new(&mut memory), Box::new(csv)])`.
pub struct MultiSink<'a>(pub Vec<Box<dyn Sink + 'a>>);

impl<'a> MultiSink<'a> {
    /// A fan-out to no sinks yet.
    pub fn new() -> Self {
        MultiSink(Vec::new())
    }

    /// Adds a sink (builder style).
    pub fn with(mut self, sink: impl Sink + 'a) -> Self {
        self.0.push(Box::new(sink));
        self
    }

    /// Adds a sink.
    pub fn push(&mut self, sink: impl Sink + 'a) {
        self.0.push(Box::new(sink));
    }

    fn each(
        &mut self,
        mut f: impl FnMut(&mut dyn Sink) -> Result<(), RecordError>,
    ) -> Result<(), RecordError> {
        let mut first = Ok(());
        for s in &mut self.0 {
            let r = f(s.as_mut());
            if first.is_ok() {
                first = r;
            }
        }
        first
    }
}

impl Default for MultiSink<'_> {
    fn default() -> Self {
        Self::new()
    }
}

impl Sink for MultiSink<'_> {
    fn begin(&mut self, channels: &[ChannelInfo]) -> Result<(), RecordError> {
        self.each(|s| s.begin(channels))
    }
    fn row(&mut self, values: &[f64]) -> Result<(), RecordError> {
        self.each(|s| s.row(values))
    }
    fn finish(&mut self) -> Result<(), RecordError> {
        self.each(|s| s.finish())
    }
}
