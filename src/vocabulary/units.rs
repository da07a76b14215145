//! Units of the edges. The model is SI throughout; knots appear only where a user or a source
//! speaks them (the command line's `--knots`, "100 kt", GenHel's schedules), converted here once.

/// One knot in m/s: one nautical mile (1852 m, exact by definition) per hour.
pub const KNOT: f64 = 1852.0 / 3600.0;

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn hundred_knots_is_51_444_metres_per_second() {
        // 100 kt = 185.2 km/h = 51.4444… m/s (not the 51.44 or 185/3.6 = 51.389 of rounded figures)
        assert!((100.0 * KNOT - 185.2 / 3.6).abs() < 1e-12);
        assert!((100.0 * KNOT - 51.444_444_444_444).abs() < 1e-11);
    }
}
