//! Units of time, length and angle, as Maya names them in `currentUnit`, `.anim` headers
//! and `fileInfo`. Internal units are Maya's: centimetres, radians, seconds (and the tick,
//! 1/141,120,000 s, which every Maya frame rate divides exactly).

use std::fmt;

/// Maya's internal time quantum: 141,120,000 ticks per second.
pub const TICKS_PER_SECOND: i64 = 141_120_000;

/// A linear unit.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum LinearUnit {
    Millimeter,
    Centimeter,
    Meter,
    Kilometer,
    Inch,
    Foot,
    Yard,
    Mile,
}

impl LinearUnit {
    /// Parses short (`cm`) and long (`centimeter`) names.
    pub fn parse(name: &str) -> Option<Self> {
        Some(match name {
            "mm" | "millimeter" | "millimetre" => LinearUnit::Millimeter,
            "cm" | "centimeter" | "centimetre" => LinearUnit::Centimeter,
            "m" | "meter" | "metre" => LinearUnit::Meter,
            "km" | "kilometer" | "kilometre" => LinearUnit::Kilometer,
            "in" | "inch" => LinearUnit::Inch,
            "ft" | "foot" => LinearUnit::Foot,
            "yd" | "yard" => LinearUnit::Yard,
            "mi" | "mile" => LinearUnit::Mile,
            _ => return None,
        })
    }

    /// The short name Maya writes.
    pub fn name(self) -> &'static str {
        match self {
            LinearUnit::Millimeter => "mm",
            LinearUnit::Centimeter => "cm",
            LinearUnit::Meter => "m",
            LinearUnit::Kilometer => "km",
            LinearUnit::Inch => "in",
            LinearUnit::Foot => "ft",
            LinearUnit::Yard => "yd",
            LinearUnit::Mile => "mi",
        }
    }

    /// Centimetres in one of this unit.
    pub fn to_cm(self) -> f64 {
        match self {
            LinearUnit::Millimeter => 0.1,
            LinearUnit::Centimeter => 1.0,
            LinearUnit::Meter => 100.0,
            LinearUnit::Kilometer => 100_000.0,
            LinearUnit::Inch => 2.54,
            LinearUnit::Foot => 30.48,
            LinearUnit::Yard => 91.44,
            LinearUnit::Mile => 160_934.4,
        }
    }
}

/// An angular unit.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum AngularUnit {
    Radian,
    Degree,
    /// Minute of arc.
    Minute,
    /// Second of arc.
    Second,
}

impl AngularUnit {
    pub fn parse(name: &str) -> Option<Self> {
        Some(match name {
            "rad" | "radian" => AngularUnit::Radian,
            "deg" | "degree" => AngularUnit::Degree,
            "min" | "angMinute" | "minute" => AngularUnit::Minute,
            "sec" | "angSecond" | "second" => AngularUnit::Second,
            _ => return None,
        })
    }

    pub fn name(self) -> &'static str {
        match self {
            AngularUnit::Radian => "rad",
            AngularUnit::Degree => "deg",
            AngularUnit::Minute => "min",
            AngularUnit::Second => "sec",
        }
    }

    /// Radians in one of this unit.
    pub fn to_rad(self) -> f64 {
        match self {
            AngularUnit::Radian => 1.0,
            AngularUnit::Degree => std::f64::consts::PI / 180.0,
            AngularUnit::Minute => std::f64::consts::PI / (180.0 * 60.0),
            AngularUnit::Second => std::f64::consts::PI / (180.0 * 3600.0),
        }
    }
}

/// A time unit: a named frame rate, or a clock unit. Stored as an exact rational number of
/// seconds per unit so that tick conversions are exact.
#[derive(Debug, Clone, PartialEq, Eq, Hash)]
pub struct TimeUnit {
    name: String,
    /// Seconds per unit = `num / den`.
    num: i64,
    den: i64,
}

impl TimeUnit {
    fn new(name: &str, num: i64, den: i64) -> Self {
        TimeUnit {
            name: name.to_string(),
            num,
            den,
        }
    }

    /// Parses Maya's names: `game film pal ntsc show palf ntscf`, `hour min sec millisec`,
    /// `23.976fps 29.97fps 29.97df 47.952fps 59.94fps 119.88fps`, `NNfps` (any whole rate,
    /// e.g. `44100fps`), and the long names `hour minute second millisecond`.
    pub fn parse(name: &str) -> Option<Self> {
        let fps = |rate: i64| Some(TimeUnit::new(name, 1, rate));
        match name {
            "game" => return fps(15),
            "film" => return fps(24),
            "pal" => return fps(25),
            "ntsc" => return fps(30),
            "show" => return fps(48),
            "palf" => return fps(50),
            "ntscf" => return fps(60),
            "hour" => return Some(TimeUnit::new(name, 3600, 1)),
            "min" | "minute" => return Some(TimeUnit::new(name, 60, 1)),
            "sec" | "second" => return Some(TimeUnit::new(name, 1, 1)),
            "millisec" | "millisecond" => return Some(TimeUnit::new(name, 1, 1000)),
            "23.976fps" => return Some(TimeUnit::new(name, 1001, 24_000)),
            "29.97fps" | "29.97df" => return Some(TimeUnit::new(name, 1001, 30_000)),
            "47.952fps" => return Some(TimeUnit::new(name, 1001, 48_000)),
            "59.94fps" => return Some(TimeUnit::new(name, 1001, 60_000)),
            "119.88fps" => return Some(TimeUnit::new(name, 1001, 120_000)),
            _ => {}
        }
        let digits = name.strip_suffix("fps")?;
        let rate: i64 = digits.parse().ok()?;
        (rate > 0 && rate <= 1_000_000).then(|| TimeUnit::new(name, 1, rate))
    }

    /// Frames per second (or 1/seconds-per-unit for clock units).
    pub fn fps(&self) -> f64 {
        self.den as f64 / self.num as f64
    }

    /// Seconds in one unit.
    pub fn seconds(&self) -> f64 {
        self.num as f64 / self.den as f64
    }

    /// Ticks in one unit (not always whole for clock rates such as `44100fps`).
    pub fn ticks(&self) -> f64 {
        (TICKS_PER_SECOND as f64) * self.num as f64 / self.den as f64
    }

    pub fn name(&self) -> &str {
        &self.name
    }

    /// Maya's default, `film` (24 fps).
    pub fn film() -> Self {
        TimeUnit::new("film", 1, 24)
    }
}

impl fmt::Display for TimeUnit {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.name)
    }
}

/// The three units a scene or .anim file is written in.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Units {
    pub linear: LinearUnit,
    pub angular: AngularUnit,
    pub time: TimeUnit,
}

impl Default for Units {
    /// Maya's defaults: centimetres, degrees, film.
    fn default() -> Self {
        Units {
            linear: LinearUnit::Centimeter,
            angular: AngularUnit::Degree,
            time: TimeUnit::film(),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn frame_rates_divide_ticks_exactly() {
        for name in [
            "game",
            "film",
            "pal",
            "ntsc",
            "show",
            "palf",
            "ntscf",
            "23.976fps",
            "29.97fps",
            "29.97df",
            "47.952fps",
            "59.94fps",
            "119.88fps",
            "2fps",
            "48000fps",
        ] {
            let u = TimeUnit::parse(name).unwrap();
            let t = u.ticks();
            assert_eq!(t, t.round(), "{name}: {t}");
        }
        assert_eq!(TimeUnit::parse("ntsc").unwrap().fps(), 30.0);
        assert_eq!(TimeUnit::parse("23.976fps").unwrap().ticks(), 5_885_880.0);
        assert!(TimeUnit::parse("0fps").is_none());
        assert!(TimeUnit::parse("fast").is_none());
    }

    #[test]
    fn lengths_and_angles() {
        assert_eq!(LinearUnit::parse("in").unwrap().to_cm(), 2.54);
        assert_eq!(LinearUnit::parse("foot").unwrap().name(), "ft");
        let deg = AngularUnit::parse("deg").unwrap();
        assert!((deg.to_rad() * 180.0 - std::f64::consts::PI).abs() < 1e-15);
        assert_eq!(AngularUnit::parse("angSecond"), Some(AngularUnit::Second));
    }
}
