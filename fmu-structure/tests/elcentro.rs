//! The bare frame (no damper) under El Centro 1940 S00E (tests/data, CC0) at 40 % intensity against the reference
//! magnitude of MODEL.md section 4: peak |x1| 3.65 mm.

use fmu_structure::{Structure, StructureParams};
use srths_numerics::SIM_STEP;

const RECORD: &str = concat!(
    env!("CARGO_MANIFEST_DIR"),
    "/../tests/data/elcentro_1940_s00e.txt"
);
/// Sampling interval of the record (s).
const RECORD_DT: f64 = 0.02;

/// Reads column 2 (ground acceleration, m/s^2) of the record; `#` lines are comments.
fn read_record() -> Vec<f64> {
    let text = std::fs::read_to_string(RECORD).expect("El Centro S00E record at tests/data");
    text.lines()
        .map(str::trim)
        .filter(|l| !l.is_empty() && !l.starts_with('#'))
        .map(|l| {
            let col: Vec<&str> = l.split_whitespace().collect();
            col[1].parse::<f64>().expect("acceleration in m/s^2")
        })
        .collect()
}

/// The record linearly interpolated at `t` (s), zero after its last sample.
fn interpolate(record: &[f64], t: f64) -> f64 {
    let pos = t / RECORD_DT;
    let k = pos.floor() as usize;
    let next = |i: usize| record.get(i).copied().unwrap_or(0.0);
    next(k) + (pos - k as f64) * (next(k + 1) - next(k))
}

#[test]
fn bare_frame_peak_first_floor_displacement_under_el_centro_at_40_percent() {
    let record = read_record();
    assert_eq!(record.len(), 2688);
    let pga = record.iter().fold(0.0f64, |m, a| m.max(a.abs()));
    assert!((pga - 3.417).abs() < 1e-3, "PGA {pga} m/s^2");

    let (intensity, tail) = (0.4, 10.0);
    let duration = record.len() as f64 * RECORD_DT + tail;
    let steps = (duration / SIM_STEP).round() as usize;
    let mut s = Structure::new(&StructureParams::NOMINAL).unwrap();
    let mut peak = 0.0f64;
    for n in 0..steps {
        // Jacobi coupling: the input sampled at t_n is held over [t_n, t_n + h].
        let a_g = intensity * interpolate(&record, n as f64 * SIM_STEP);
        s.step(a_g, 0.0, SIM_STEP);
        peak = peak.max(s.displacements()[0].abs());
    }
    println!("peak |x1| = {:.4} mm", peak * 1e3);
    // MODEL.md quotes 3.65 mm (3 digits, so +-0.005 mm from rounding alone); 1 % admits that and
    // the small differences in how the record is resampled, but not a unit or sign slip, a
    // wrong intensity (the response is linear: 10 % off) or a damping ratio off by 10 %.
    let reference = 3.65e-3;
    assert!(
        (peak - reference).abs() <= 0.01 * reference,
        "peak |x1| = {} mm, reference 3.65 mm",
        peak * 1e3
    );
    // The 10 s tail lets the response die out: the frame is back near rest at the end.
    assert!(s.displacements()[0].abs() < 1e-3 * peak);
}
