#!/usr/bin/env python3
"""Writes data/metocean/pacwave_1995_hourly.csv from the hourly 1995 point series of the U.S. DOE
WPTO high-resolution wave hindcast at the PacWave site off Newport, Oregon (44.567 N, 124.229 W,
water depth 67.7 m), as distributed with MHKiT-Python v1.1.0:
examples/data/wave/hindcast/single_year_hindcast_multiparam.csv (and _meta.csv).

Usage: make_pacwave_1995.py <single_year_hindcast_multiparam.csv> <out.csv>

What it does (and nothing else):
* renames the columns to the campaign series format: time (ISO 8601, UTC), hs [m]
  (significant_wave_height_0), tp [s] (peak_period_0), direction [deg]: the direction the waves
  come from, clockwise from true north (the campaign convention), computed as
  (270 deg - mean_wave_direction_0) mod 360, and direction_source [deg] = mean_wave_direction_0 as
  printed. The source does not state its direction convention; its values (315-67 deg all year)
  are a propagation direction counter-clockwise from east: read so, the waves come from SW-WSW in
  winter and from WNW-NW in summer, the known climate of the Oregon coast, whereas read as a
  nautical coming-from direction they would come from the land (data/metocean/README.md);
* fills the missing hours: the source lacks 00:00 UTC of the first day of every month (12 hours);
  the series starts at 1995-01-01T01:00Z (the first recorded hour) and each of the 11 interior
  gaps of one hour is filled with Hs linearly interpolated between its neighbours, Tp of the hour
  before (Tp is reported on the model's discrete frequency bins, so it is not interpolated) and
  the circular mean of the neighbouring directions; those rows carry filled = 1;
* keeps every recorded value as printed in the source.
Standard library only.
"""
import csv
import math
import sys
from datetime import datetime, timedelta, timezone

src, out = sys.argv[1], sys.argv[2]
rows = []
with open(src, newline="") as f:
    r = csv.reader(f)
    header = next(r)
    assert header == ["time_index", "significant_wave_height_0", "peak_period_0",
                      "mean_wave_direction_0"], header
    for t, hs, tp, d in r:
        rows.append((datetime.fromisoformat(t), hs, tp, d))

hour = timedelta(hours=1)
filled = 0
with open(out, "w", newline="") as f:
    f.write("# PacWave (off Newport, Oregon, 44.567 N 124.229 W, depth 67.7 m), 1995, hourly.\n")
    f.write("# U.S. DOE WPTO high-resolution wave hindcast (PNNL/NREL), point gid 87, as distributed\n")
    f.write("# with MHKiT-Python v1.1.0. Source, licence notice and processing: data/metocean/README.md.\n")
    f.write("# direction: where the waves come from, clockwise from true north, = (270 - direction_source)\n")
    f.write("# mod 360; direction_source: mean_wave_direction_0 as in the source. filled = 1: an hour\n")
    f.write("# missing in the source, interpolated (scripts/metocean/make_pacwave_1995.py).\n")
    w = csv.writer(f, lineterminator="\n")
    w.writerow(["time", "hs [m]", "tp [s]", "direction [deg]", "direction_source [deg]", "filled"])
    for i, (t, hs, tp, d) in enumerate(rows):
        if i > 0:
            prev = rows[i - 1]
            gap = t - prev[0]
            assert gap in (hour, 2 * hour), (prev[0], t)
            if gap == 2 * hour:
                a, b = math.radians(float(prev[3])), math.radians(float(d))
                mean = math.degrees(math.atan2(math.sin(a) + math.sin(b),
                                               math.cos(a) + math.cos(b))) % 360.0
                w.writerow([(t - hour).strftime("%Y-%m-%dT%H:%MZ"),
                            f"{(float(prev[1]) + float(hs)) / 2:.7g}", prev[2],
                            f"{(270.0 - mean) % 360.0:.6g}", f"{mean:.6g}", 1])
                filled += 1
        w.writerow([t.astimezone(timezone.utc).strftime("%Y-%m-%dT%H:%MZ"), hs, tp,
                    f"{(270.0 - float(d)) % 360.0:.6g}", d, 0])
print(f"{len(rows) + filled} hours, {filled} filled", file=sys.stderr)
