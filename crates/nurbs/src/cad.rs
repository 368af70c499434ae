//! CAD files of body-point paths: STEP (ISO 10303-21, AP214) and IGES 5.3 (entity 126),
//! one rational B-spline curve per point, every number with 17 significant digits (it
//! reads back to the same `f64`).
//!
//! ```
//! use rational_motion_nurbs::cad::{CadOptions, LengthUnit, step};
//! use rational_motion_nurbs::nalgebra::{Point3, Vector4};
//! use rational_motion_nurbs::{PathNurbs, positive_pieces};
//!
//! // a quarter circle's worth of homogeneous control points (ωP, ω), all weights positive
//! let h: [Vector4<f64>; 7] = std::array::from_fn(|j| {
//!     let a = j as f64 / 6.0 * std::f64::consts::FRAC_PI_2;
//!     Vector4::new(a.cos(), a.sin(), 0.0, 1.0)
//! });
//! let path = PathNurbs::join(Point3::origin(), &positive_pieces(0, &h).unwrap())?;
//! let text = step(&[path], &CadOptions::DEFAULT.with_unit(LengthUnit::Metre));
//! assert!(text.starts_with("ISO-10303-21;"));
//! assert_eq!(text.matches("RATIONAL_B_SPLINE_CURVE(").count(), 1);
//! assert!(text.contains("SI_UNIT($,.METRE.)"));
//! # Ok::<(), rational_motion_nurbs::poly::PolyError>(())
//! ```

use crate::{PathNurbs, RationalBSpline};
use std::fmt::Write as _;

/// The length unit the coordinates are in (the motion file has none: the user says).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[non_exhaustive]
pub enum LengthUnit {
    /// Millimetres (the usual unit of CAD files and robot cells).
    Millimetre,
    /// Metres.
    Metre,
}

impl LengthUnit {
    /// The unit's SI symbol: `"mm"` or `"m"`.
    #[must_use]
    pub const fn symbol(self) -> &'static str {
        match self {
            Self::Millimetre => "mm",
            Self::Metre => "m",
        }
    }
}

/// A moment in UTC, to the second: when a CAD file was written (STEP's `time_stamp`, IGES's
/// dates of the file and of its last change).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Timestamp {
    year: u32,
    month: u32,
    day: u32,
    seconds_of_day: u32,
}

impl Timestamp {
    /// 1970-01-01 00:00:00 UTC.
    pub const UNIX_EPOCH: Self = Self {
        year: 1970,
        month: 1,
        day: 1,
        seconds_of_day: 0,
    };

    /// The moment `seconds` after the Unix epoch (what `SystemTime` and
    /// `SOURCE_DATE_EPOCH` count), in the proleptic Gregorian calendar.
    #[must_use]
    pub const fn from_unix(seconds: u64) -> Self {
        // days to a civil date: Howard Hinnant's `civil_from_days`, on eras of 400 years
        // (146 097 days) counted from 0000-03-01, so that the leap day ends a year
        let days = seconds / 86_400;
        let z = days + 719_468;
        let era = z / 146_097;
        let doe = z - era * 146_097;
        let yoe = (doe - doe / 1460 + doe / 36_524 - doe / 146_096) / 365;
        let doy = doe - (365 * yoe + yoe / 4 - yoe / 100);
        let mp = (5 * doy + 2) / 153;
        let day = doy - (153 * mp + 2) / 5 + 1;
        let month = if mp < 10 { mp + 3 } else { mp - 9 };
        let year = yoe + era * 400 + if month <= 2 { 1 } else { 0 };
        Self {
            year: year as u32,
            month: month as u32,
            day: day as u32,
            seconds_of_day: (seconds % 86_400) as u32,
        }
    }

    /// ISO 8601, as STEP writes it: `2026-12-17T18:10:00`.
    #[must_use]
    pub fn iso8601(&self) -> String {
        let (h, m, s) = self.clock();
        format!(
            "{:04}-{:02}-{:02}T{h:02}:{m:02}:{s:02}",
            self.year, self.month, self.day
        )
    }

    /// As IGES writes it: `20261217.181000`.
    #[must_use]
    pub fn iges(&self) -> String {
        let (h, m, s) = self.clock();
        format!(
            "{:04}{:02}{:02}.{h:02}{m:02}{s:02}",
            self.year, self.month, self.day
        )
    }

    fn clock(&self) -> (u32, u32, u32) {
        let t = self.seconds_of_day;
        (t / 3600, t / 60 % 60, t % 60)
    }
}

/// Options of the CAD writers.
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub struct CadOptions {
    /// The unit of the coordinates.
    ///
    /// Default value: [`LengthUnit::Millimetre`].
    pub unit: LengthUnit,
    /// The modelling tolerance written into the file (the distance below which a CAD
    /// system treats points as equal), in the file's unit.
    ///
    /// Default value: `1e-7`.
    pub tolerance: f64,
    /// The file's name as its header records it (STEP's `FILE_NAME`, IGES's global
    /// section): the name it is written to.
    ///
    /// Default value: `"paths"`.
    pub file_name: std::borrow::Cow<'static, str>,
    /// When the file was written.
    ///
    /// Default value: [`Timestamp::UNIX_EPOCH`] (a constant, so that the default output
    /// is reproducible; `ratmotion export` gives the time it writes, or
    /// `SOURCE_DATE_EPOCH`).
    pub timestamp: Timestamp,
}

impl CadOptions {
    /// The defaults: millimetres, tolerance 1e-7, named `paths`, written at the Unix epoch.
    pub const DEFAULT: Self = Self {
        unit: LengthUnit::Millimetre,
        tolerance: 1e-7,
        file_name: std::borrow::Cow::Borrowed("paths"),
        timestamp: Timestamp::UNIX_EPOCH,
    };

    /// With the name the file is written to.
    #[must_use]
    pub fn with_file_name(mut self, name: impl Into<String>) -> Self {
        self.file_name = std::borrow::Cow::Owned(name.into());
        self
    }

    /// With the time the file is written.
    #[must_use]
    pub const fn with_timestamp(mut self, timestamp: Timestamp) -> Self {
        self.timestamp = timestamp;
        self
    }

    /// With this unit.
    #[must_use]
    pub fn with_unit(mut self, unit: LengthUnit) -> Self {
        self.unit = unit;
        self
    }

    /// With this tolerance.
    #[must_use]
    pub fn with_tolerance(mut self, tolerance: f64) -> Self {
        self.tolerance = tolerance;
        self
    }
}

impl Default for CadOptions {
    fn default() -> Self {
        Self::DEFAULT
    }
}

/// `text` in printable ASCII, anything else replaced by `_`: what both headers can hold
/// without escapes (ISO 10303-21 §6.3.3 has escapes for the rest; a file name needs none).
fn printable(text: &str) -> String {
    text.chars()
        .map(|c| {
            if c == ' ' || c.is_ascii_graphic() {
                c
            } else {
                '_'
            }
        })
        .collect()
}

/// A STEP string's contents: [`printable`], `'` doubled and `\` written `\\`.
fn step_string(text: &str) -> String {
    printable(text).replace('\\', "\\\\").replace('\'', "''")
}

/// An IGES Hollerith string, `nHtext`, of [`printable`] text.
fn hollerith(text: &str) -> String {
    let text = printable(text);
    format!("{}H{text}", text.len())
}

/// A real with 17 significant digits, in the form both STEP and IGES read
/// (`-1.2345678901234567E-3`): every `f64` reads back exactly.
fn real(x: f64) -> String {
    // −0 is written as 0 (some readers choke on "-0.")
    let x = if x == 0.0 { 0.0 } else { x };
    format!("{x:.16E}")
}

/// A STEP file (ISO 10303-21, AP214 `AUTOMOTIVE_DESIGN`) holding one
/// `B_SPLINE_CURVE_WITH_KNOTS` + `RATIONAL_B_SPLINE_CURVE` per path, in a geometric curve
/// set of one product, with the length unit and tolerance of `options`.
pub fn step(paths: &[PathNurbs], options: &CadOptions) -> String {
    let mut out = String::with_capacity(4096 + paths.len() * 4096);
    let unit = match options.unit {
        LengthUnit::Millimetre => "SI_UNIT(.MILLI.,.METRE.)",
        LengthUnit::Metre => "SI_UNIT($,.METRE.)",
    };
    out.push_str("ISO-10303-21;\nHEADER;\n");
    out.push_str(
        "FILE_DESCRIPTION(('body-point paths of a rational motion, one NURBS per point'),'2;1');\n",
    );
    let _ = writeln!(
        out,
        "FILE_NAME('{}','{}',(''),(''),'rational-motion {}','rational-motion','');",
        step_string(&options.file_name),
        options.timestamp.iso8601(),
        env!("CARGO_PKG_VERSION")
    );
    out.push_str("FILE_SCHEMA(('AUTOMOTIVE_DESIGN { 1 0 10303 214 1 1 1 1 }'));\nENDSEC;\nDATA;\n");
    out.push_str(
        "#1=APPLICATION_CONTEXT('core data for automotive mechanical design processes');\n\
         #2=APPLICATION_PROTOCOL_DEFINITION('international standard','automotive_design',2000,#1);\n\
         #3=PRODUCT_CONTEXT('',#1,'mechanical');\n\
         #4=PRODUCT('paths','body-point paths','',(#3));\n\
         #5=PRODUCT_RELATED_PRODUCT_CATEGORY('part',$,(#4));\n\
         #6=PRODUCT_DEFINITION_FORMATION('','',#4);\n\
         #7=PRODUCT_DEFINITION_CONTEXT('part definition',#1,'design');\n\
         #8=PRODUCT_DEFINITION('design','',#6,#7);\n\
         #9=PRODUCT_DEFINITION_SHAPE('','',#8);\n",
    );
    let _ = writeln!(out, "#10=(LENGTH_UNIT()NAMED_UNIT(*){unit});");
    out.push_str(
        "#11=(NAMED_UNIT(*)PLANE_ANGLE_UNIT()SI_UNIT($,.RADIAN.));\n\
         #12=(NAMED_UNIT(*)SI_UNIT($,.STERADIAN.)SOLID_ANGLE_UNIT());\n",
    );
    let _ = writeln!(
        out,
        "#13=UNCERTAINTY_MEASURE_WITH_UNIT(LENGTH_MEASURE({}),#10,'distance_accuracy_value','confusion accuracy');",
        real(options.tolerance)
    );
    out.push_str(
        "#14=(GEOMETRIC_REPRESENTATION_CONTEXT(3)GLOBAL_UNCERTAINTY_ASSIGNED_CONTEXT((#13))\
         GLOBAL_UNIT_ASSIGNED_CONTEXT((#10,#11,#12))REPRESENTATION_CONTEXT('paths','3D'));\n",
    );
    // the curves, then the set that holds them and the representation of the product
    let mut next = 100;
    let mut curves = Vec::with_capacity(paths.len());
    for (i, path) in paths.iter().enumerate() {
        let c = path.curve();
        let first = next;
        for p in c.poles() {
            let _ = writeln!(
                out,
                "#{next}=CARTESIAN_POINT('',({},{},{}));",
                real(p.x),
                real(p.y),
                real(p.z)
            );
            next += 1;
        }
        let poles: Vec<String> = (first..next).map(|k| format!("#{k}")).collect();
        let knots = c.distinct_knots();
        let p = path.point();
        let _ = writeln!(
            out,
            "#{next}=(BOUNDED_CURVE()B_SPLINE_CURVE({},({}),.UNSPECIFIED.,.F.,.F.)\
             B_SPLINE_CURVE_WITH_KNOTS(({}),({}),.UNSPECIFIED.)CURVE()GEOMETRIC_REPRESENTATION_ITEM()\
             RATIONAL_B_SPLINE_CURVE(({}))REPRESENTATION_ITEM('path {} of body point [{}, {}, {}]'));",
            c.degree(),
            poles.join(","),
            knots
                .iter()
                .map(|(_, m)| m.to_string())
                .collect::<Vec<_>>()
                .join(","),
            knots
                .iter()
                .map(|(k, _)| real(*k))
                .collect::<Vec<_>>()
                .join(","),
            c.weights()
                .iter()
                .map(|w| real(*w))
                .collect::<Vec<_>>()
                .join(","),
            i + 1,
            p.x,
            p.y,
            p.z
        );
        curves.push(format!("#{next}"));
        next += 1;
    }
    let set = next;
    let _ = writeln!(
        out,
        "#{set}=GEOMETRIC_CURVE_SET('paths',({}));",
        curves.join(",")
    );
    let _ = writeln!(
        out,
        "#{}=GEOMETRICALLY_BOUNDED_WIREFRAME_SHAPE_REPRESENTATION('paths',(#{set}),#14);",
        set + 1
    );
    let _ = writeln!(
        out,
        "#{}=SHAPE_DEFINITION_REPRESENTATION(#9,#{});",
        set + 2,
        set + 1
    );
    out.push_str("ENDSEC;\nEND-ISO-10303-21;\n");
    out
}

/// An IGES 5.3 file holding one rational B-spline curve (entity 126) per path, with the
/// length unit and tolerance of `options`.
pub fn iges(paths: &[PathNurbs], options: &CadOptions) -> String {
    let mut lines: Vec<String> = Vec::new();
    let record = |text: &str, section: char, seq: usize| format!("{text:<72}{section}{seq:>7}");
    // Start section
    lines.push(record(
        "body-point paths of a rational motion, one NURBS (entity 126) per point",
        'S',
        1,
    ));
    // Global section: parameter delimiter, record delimiter, names, precision, units …
    let (unit_flag, unit_name) = match options.unit {
        LengthUnit::Millimetre => (2, "2HMM"),
        LengthUnit::Metre => (6, "1HM"),
    };
    let max_coord = paths
        .iter()
        .flat_map(|p| p.curve().poles())
        .fold(0.0f64, |m, p| m.max(p.coords.amax()));
    let global = [
        "1H,".to_string(),
        "1H;".to_string(),
        "5Hpaths".to_string(),
        hollerith(&options.file_name),
        "15Hrational-motion".to_string(),
        format!(
            "{}H{}",
            env!("CARGO_PKG_VERSION").len(),
            env!("CARGO_PKG_VERSION")
        ),
        "32".to_string(),
        "308".to_string(),
        "15".to_string(),
        "308".to_string(),
        "15".to_string(),
        "5Hpaths".to_string(),
        "1.0".to_string(),
        unit_flag.to_string(),
        unit_name.to_string(),
        "1".to_string(),
        "0.0".to_string(),
        hollerith(&options.timestamp.iges()),
        real(options.tolerance),
        real(max_coord.max(1.0)),
        "0H".to_string(),
        "0H".to_string(),
        "11".to_string(),
        "0".to_string(),
        hollerith(&options.timestamp.iges()),
    ];
    let global_text = global.join(",") + ";";
    let mut seq_g = 0;
    for chunk in split_records(&global_text, 72) {
        seq_g += 1;
        lines.push(record(&chunk, 'G', seq_g));
    }
    // Parameter data per curve, then the directory entries pointing at it
    let mut directory: Vec<String> = Vec::new();
    let mut parameters: Vec<String> = Vec::new();
    for (i, path) in paths.iter().enumerate() {
        let de = 2 * i + 1;
        let text = entity_126(path.curve());
        let first_line = parameters.len() + 1;
        for chunk in split_records(&text, 64) {
            let seq = parameters.len() + 1;
            parameters.push(format!("{chunk:<64}{de:>8}P{seq:>7}"));
        }
        let count = parameters.len() + 1 - first_line;
        let d1 = format!(
            "{:>8}{:>8}{:>8}{:>8}{:>8}{:>8}{:>8}{:>8}{:>8}",
            126, first_line, 0, 0, 0, 0, 0, 0, "00000000"
        );
        let d2 = format!(
            "{:>8}{:>8}{:>8}{:>8}{:>8}{:>8}{:>8}{:>8}{:>8}",
            126,
            0,
            0,
            count,
            0,
            "",
            "",
            format!("PATH{}", i + 1),
            0
        );
        directory.push(record(&d1, 'D', de));
        directory.push(record(&d2, 'D', de + 1));
    }
    lines.extend(directory.iter().cloned());
    lines.extend(parameters.iter().cloned());
    lines.push(record(
        &format!(
            "S{:>7}G{:>7}D{:>7}P{:>7}",
            1,
            seq_g,
            directory.len(),
            parameters.len()
        ),
        'T',
        1,
    ));
    let mut out = lines.join("\n");
    out.push('\n');
    out
}

/// The parameter data of entity 126 (rational B-spline curve).
fn entity_126(c: &RationalBSpline) -> String {
    let poles = c.poles();
    let k = poles.len() - 1;
    let (a, b) = c.domain();
    let mut fields: Vec<String> = vec![
        "126".into(),
        k.to_string(),
        c.degree().to_string(),
        // not planar, open, rational, not periodic
        "0".into(),
        "0".into(),
        "0".into(),
        "0".into(),
    ];
    fields.extend(c.knots().iter().map(|x| real(*x)));
    fields.extend(c.weights().iter().map(|x| real(*x)));
    for p in &poles {
        fields.extend([real(p.x), real(p.y), real(p.z)]);
    }
    fields.extend([real(a), real(b), real(0.0), real(0.0), real(0.0)]);
    fields.join(",") + ";"
}

/// Splits `text` into records of at most `width` characters, breaking after a delimiter
/// (`,` or `;`) so that no field is cut (fields are shorter than a record).
fn split_records(text: &str, width: usize) -> Vec<String> {
    let mut out = Vec::new();
    let mut line = String::new();
    for field in text.split_inclusive([',', ';']) {
        if line.len() + field.len() > width && !line.is_empty() {
            out.push(std::mem::take(&mut line));
        }
        line.push_str(field);
    }
    if !line.is_empty() {
        out.push(line);
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn timestamps_are_the_civil_dates_of_unix_seconds() {
        // values of `date -u -d @SECONDS`: the epoch, a leap day, the turn of a century
        // that is a leap year, and the end of a year
        for (seconds, iso, iges) in [
            (0, "1970-01-01T00:00:00", "19700101.000000"),
            (951_782_400, "2000-02-29T00:00:00", "20000229.000000"),
            (1_709_251_199, "2024-02-29T23:59:59", "20240229.235959"),
            (1_767_225_599, "2025-12-31T23:59:59", "20251231.235959"),
            (4_107_542_400, "2100-03-01T00:00:00", "21000301.000000"),
        ] {
            let t = Timestamp::from_unix(seconds);
            assert_eq!(t.iso8601(), iso);
            assert_eq!(t.iges(), iges);
        }
    }

    #[test]
    fn names_are_quoted_for_step_and_counted_for_iges() {
        assert_eq!(step_string("it's a\\b\u{e9}"), "it''s a\\\\b_");
        assert_eq!(hollerith("part 1.igs"), "10Hpart 1.igs");
        assert_eq!(hollerith("d\u{e9}j\u{e0}"), "4Hd_j_");
    }
}
