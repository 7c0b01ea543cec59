//! Output benchmark: a sweep written as CSV and JSON, streamed (this crate) against the
//! method before the analysis layer (every row kept, then one string built with
//! `format!`), in the same run. Reports nanoseconds per speed of formatting alone (the
//! roots are computed once, outside the timing) and peak heap memory of a whole sweep
//! (a counting allocator).
//!
//! `cargo bench -p bikestab-analysis --bench export`

use bikestab_analysis::export::Format;
use bikestab_analysis::roots::{csv_row, write_sweep, SweepRequest, Target};
use bikestab_model::model::{Model, ModelId};
use bikestab_model::modes::{sweep, ModalRoot, ModalRoots};
use std::alloc::{GlobalAlloc, Layout, System};
use std::sync::atomic::{AtomicUsize, Ordering::Relaxed};
use std::time::Instant;

struct Counting;
static NOW: AtomicUsize = AtomicUsize::new(0);
static PEAK: AtomicUsize = AtomicUsize::new(0);

unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, l: Layout) -> *mut u8 {
        let n = NOW.fetch_add(l.size(), Relaxed) + l.size();
        PEAK.fetch_max(n, Relaxed);
        unsafe { System.alloc(l) }
    }
    unsafe fn dealloc(&self, p: *mut u8, l: Layout) {
        NOW.fetch_sub(l.size(), Relaxed);
        unsafe { System.dealloc(p, l) }
    }
}

#[global_allocator]
static A: Counting = Counting;

fn reset_peak() -> usize {
    let now = NOW.load(Relaxed);
    PEAK.store(now, Relaxed);
    now
}

fn peak_since(base: usize) -> f64 {
    (PEAK.load(Relaxed).saturating_sub(base)) as f64 / 1e6
}

/// The CSV of a sweep as the CLI built it before the analysis layer: `format!` per field,
/// Display formatting of floats, the whole text in memory.
fn old_csv(rows: &[ModalRoots], id: ModelId) -> String {
    let n = rows.first().map(|r| r.roots.len()).unwrap_or(0);
    let mut s = "speed_m_per_s,speed_mph,model,stable,max_re_per_s".to_string();
    for k in 1..=n {
        s += &format!(",root{k}_mode,root{k}_re_per_s,root{k}_im_per_s");
    }
    s += "\n";
    for r in rows {
        s += &format!(
            "{},{},{},{},{}",
            r.speed,
            r.speed / 0.44704,
            id.name(),
            r.is_stable(),
            r.max_real()
        );
        let mut by_track: Vec<&ModalRoot> = r.roots.iter().collect();
        by_track.sort_by_key(|x| x.track);
        for x in by_track {
            s += &format!(",{},{},{}", x.mode.key_for(id), x.value.re, x.value.im);
        }
        s += "\n";
    }
    s
}

fn main() {
    let bike = bikestab_model::calspan::CalspanBicycle::TABLE6;
    let model = Model::new(ModelId::CalspanReduced, bike).expect("Table 6 is valid");
    let n = 200_000usize;
    let speeds: Vec<f64> = (0..n)
        .map(|k| (1.0 + 39.0 * k as f64 / (n - 1) as f64) * 0.44704)
        .collect();
    let rows = sweep(&model, &speeds).expect("the sweep solves");
    println!("bikestab output benchmark: a sweep of {n} speeds (1 to 40 mph, calspan-reduced), best of 5, one thread");
    // Formatting alone, CSV: old (format!) vs new (ryu, one reused line buffer).
    let mut best_old = f64::INFINITY;
    let mut best_new = f64::INFINITY;
    for _ in 0..5 {
        let t = Instant::now();
        let s = old_csv(&rows, ModelId::CalspanReduced);
        best_old = best_old.min(t.elapsed().as_secs_f64());
        std::hint::black_box(s);
        let t = Instant::now();
        let mut line: Vec<u8> = Vec::with_capacity(512);
        let mut bytes = 0usize;
        for (k, r) in rows.iter().enumerate() {
            line.clear();
            csv_row(
                &mut line,
                1.0 + 39.0 * k as f64 / (n - 1) as f64,
                r,
                ModelId::CalspanReduced,
                r.is_stable(),
            );
            bytes += line.len();
        }
        best_new = best_new.min(t.elapsed().as_secs_f64());
        std::hint::black_box(bytes);
    }
    println!("{:<44}{:>12}{:>12}", "CSV formatting only", "ns/speed", "");
    println!(
        "{:<44}{:>12.1}",
        "  before (format!, whole text in memory)",
        best_old * 1e9 / n as f64
    );
    println!(
        "{:<44}{:>12.1}   target <= 300 ns/speed",
        "  now (streamed rows, shortest round trip)",
        best_new * 1e9 / n as f64
    );
    drop(rows);
    // Peak heap of a whole sweep, end to end (solve + format), by size.
    println!(
        "{:<44}{:>14}{:>14}",
        "peak heap of a whole sweep (MB)", "before", "now"
    );
    for &points in &[10_000u64, 100_000, 1_000_000] {
        let req = SweepRequest {
            target: Target::new("baseline"),
            from: None,
            to: None,
            points,
        };
        let mut old_peak = f64::NAN;
        if points <= 100_000 {
            // The old method keeps every row and the whole text; 1e6 is left out (~1 GB).
            let base = reset_peak();
            let sp: Vec<f64> = (0..points)
                .map(|k| (1.0 + 39.0 * k as f64 / (points - 1) as f64) * 0.44704)
                .collect();
            let rows = sweep(&model, &sp).expect("solves");
            let s = old_csv(&rows, ModelId::CalspanReduced);
            old_peak = peak_since(base);
            std::hint::black_box(s);
        }
        for (name, f) in [("CSV", Format::Csv), ("JSON", Format::Json)] {
            let base = reset_peak();
            let t = Instant::now();
            write_sweep(&req, f, &mut std::io::sink()).expect("the sweep writes");
            let el = t.elapsed().as_secs_f64();
            println!(
                "  {points:>9} speeds, {name:<4} ({:>6.0} ns/speed end to end){:>10}{:>14.2}   target < 64 MB",
                el * 1e9 / points as f64,
                if name == "CSV" && old_peak.is_finite() { format!("{old_peak:.1}") } else { "—".into() },
                peak_since(base)
            );
        }
    }
}
