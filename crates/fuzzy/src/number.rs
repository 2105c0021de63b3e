//! Numbers as FLL, FIS and Gauntlet's CSV write and read them.

/// Parse a number as FLL (and Gauntlet's CSV) writes them: decimal, `nan`, `inf`, `-inf`.
pub fn parse_number(text: &str) -> Option<f64> {
    match text {
        "nan" | "NaN" => Some(f64::NAN),
        "inf" | "+inf" => Some(f64::INFINITY),
        "-inf" => Some(f64::NEG_INFINITY),
        _ => text.parse::<f64>().ok(),
    }
}

/// Format a number so it reads back to the same f64, spelling NaN and ∞ as fuzzylite does.
pub fn format_number(x: f64) -> String {
    if x.is_nan() {
        "nan".into()
    } else if x == f64::INFINITY {
        "inf".into()
    } else if x == f64::NEG_INFINITY {
        "-inf".into()
    } else {
        // Shortest text that reads back to the same f64 (exponent form for tiny values).
        format!("{x:?}")
    }
}
