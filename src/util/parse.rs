//! Parsers of the small values the command line takes (counts, rates, sizes), each with an error
//! that says what was expected.

/// A count that must be at least 1 (0 epochs, attempts or labels would report on nothing).
pub fn at_least_one(s: &str) -> Result<usize, String> {
    match s.trim().parse::<usize>() {
        Ok(0) => Err("must be at least 1".into()),
        Ok(n) => Ok(n),
        Err(_) => Err(format!("'{s}' is not a whole number")),
    }
}

/// A rate that must be a finite number above 0.
pub fn positive_rate(s: &str) -> Result<f64, String> {
    match s.trim().parse::<f64>() {
        Ok(v) if v.is_finite() && v > 0.0 => Ok(v),
        Ok(v) => Err(format!("must be a finite number above 0, not {v}")),
        Err(_) => Err(format!("'{s}' is not a number")),
    }
}

/// A temperature or weight that must be a finite number at least 0.
pub fn non_negative_f32(s: &str) -> Result<f32, String> {
    match s.trim().parse::<f32>() {
        Ok(v) if v.is_finite() && v >= 0.0 => Ok(v),
        Ok(v) => Err(format!("must be a finite number at least 0, not {v}")),
        Err(_) => Err(format!("'{s}' is not a number")),
    }
}

/// An image size in pixels, `WxH`.
pub fn pixel_size(s: &str) -> Result<(u32, u32), String> {
    let (w, h) = s
        .split_once('x')
        .ok_or_else(|| format!("expected WxH, got '{s}'"))?;
    let parse = |v: &str| {
        v.trim()
            .parse::<u32>()
            .map_err(|_| format!("'{v}' is not a pixel count"))
    };
    Ok((parse(w)?, parse(h)?))
}

/// A window size in points, `WIDTHxHEIGHT`, each from 200 to 10000.
pub fn window_size(s: &str) -> Result<[f32; 2], String> {
    let (w, h) = s
        .split_once(['x', 'X'])
        .ok_or_else(|| format!("expected WIDTHxHEIGHT such as 1920x1080, not '{s}'"))?;
    let parse = |v: &str| {
        v.trim()
            .parse::<f32>()
            .ok()
            .filter(|v| v.is_finite() && (200.0..=10000.0).contains(v))
            .ok_or_else(|| format!("'{v}' in '{s}' is not a size from 200 to 10000"))
    };
    Ok([parse(w)?, parse(h)?])
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn values_and_their_errors() {
        assert_eq!(at_least_one(" 3 "), Ok(3));
        assert!(at_least_one("0").is_err());
        assert!(at_least_one("-1").is_err());
        assert_eq!(positive_rate("1e-3"), Ok(1e-3));
        assert!(positive_rate("0").is_err() && positive_rate("NaN").is_err());
        assert_eq!(non_negative_f32("0"), Ok(0.0));
        assert!(non_negative_f32("-0.1").is_err() && non_negative_f32("inf").is_err());
        assert_eq!(pixel_size("640x480"), Ok((640, 480)));
        assert!(pixel_size("640").is_err());
        assert_eq!(window_size("1920X1080"), Ok([1920.0, 1080.0]));
        assert!(window_size("100x100").is_err());
    }
}
