use bearing_dynamics::*;
fn main() {
    let args: Vec<String> = std::env::args().collect();
    let which = args.get(1).map(|s| s.as_str()).unwrap_or("cwru");
    let tol: f64 = args.get(2).map(|s| s.parse().unwrap()).unwrap_or(1e-6);
    let mut case = if which == "cwru" { Case::cwru_6205_outer() } else { Case::paper_6307_ball() };
    case.solver = case.solver.tightened(1e-6 / tol);
    if let Some(p) = args.get(3) {
        case.defects[0].profile = match p.as_str() { "rect" => DefectProfile::Rectangular, "sine" => DefectProfile::HalfSine, _ => DefectProfile::Pivot };
    }
    if args.get(4).map(|s| s == "healthy").unwrap_or(false) { case.defects.clear(); }
    if args.get(4).map(|s| s == "ball").unwrap_or(false) { case.defects[0].location = DefectLocation::Ball { ball: 0, spin_phase: 1.5707963 }; }
    if args.get(4).map(|s| s == "inner").unwrap_or(false) { case.defects[0].location = DefectLocation::Inner { angle: 0.0 }; }
    if let Ok(r) = std::env::var("RECORD") { case.recording.record_time = r.parse().unwrap(); }
    if let Some(b) = args.get(5) { let v: Vec<f64> = b.split(',').map(|x| x.parse().unwrap()).collect(); case.envelope.band_low = Some(v[0]); case.envelope.band_high = Some(v[1]); }
    let mut ws = Workspace::new();
    let t0 = std::time::Instant::now();
    let r = simulate(&case, &mut ws, &mut NoSink).unwrap();
    let wall = t0.elapsed().as_secs_f64();
    println!("wall {:.4} s steps {} rej {} rhs {}", wall, r.solver.steps, r.solver.rejected_steps, r.solver.rhs_evals);
    for (c, q, s) in r.channels.iter() {
        if matches!(c, Channel::PedestalX | Channel::PedestalY | Channel::ResonatorY) {
            println!("{:12} {:13} peak {:.6e} rms {:.6e} crest {:.3} kurt {:.3}", c.name(), q.name(), s.peak, s.rms, s.crest, s.kurtosis);
        }
    }
    println!("{:?}", r.envelope);
    println!("{:?}", r.frequencies);
    dump(&ws);
}
#[allow(dead_code)]
fn dump(ws: &Workspace) {
    let (s, bw) = ws.envelope_spectrum();
    let mut v: Vec<(f64, f64)> = s.iter().enumerate().map(|(k, a)| (k as f64 * bw, *a)).filter(|(f, _)| *f >= 20.0 && *f <= 500.0).collect();
    v.sort_by(|a, b| b.1.partial_cmp(&a.1).unwrap());
    for (f, a) in v.iter().take(15) { println!("  {f:7.1} Hz  {a:.4e}"); }
}
