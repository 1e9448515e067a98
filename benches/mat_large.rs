//! Reading a large MAT file (run with `cargo bench --bench mat_large`, after
//! `cargo build --release`): a 5-million-sample steady-state record of seven double
//! channels (280 MB of channel data, [`vdyn_mat::synthetic`]), written in two layouts as
//! MATLAB writes them: a compressed `-v7` Level 5 file (each variable one zlib stream, level
//! 6, as Octave writes it too) and a `-v7.3` file (HDF5, each channel a chunked, deflated
//! dataset of 65536-element chunks). For each file:
//!
//! - `vdyn inspect` on it as a process (read, validated and summarised): CPU time and peak
//!   resident memory, the latter from `wait4`'s rusage of that child alone (its maximum RSS,
//!   what `/usr/bin/time -v` reports), against 3 s and 1.2× the channels' bytes;
//! - `vdyn inspect --headers-only` the same way, against 50 MB;
//! - `vdyn inspect` of the file named for the bundled `unloaded` case, in a data folder with
//!   the bundled vehicle.toml, whose `[sensors]` table has the record corrected to the CG
//!   (delays, lever arm, roll from the gradient, road frame, slip sensor) before it is
//!   summarised, against 3 s and 1.3× the channels' bytes;
//! - `vdyn fit cornering` of the `-v7` file there (named as the steady-state test), figures
//!   and fit file written, against 5 s and 1.3×;
//! - the reader in this process on one thread (`vdyn_mat::read_path`): inflate and decode
//!   throughput in MB of channel data per second, against 200 MB/s.
//!
//! The files are generated in a temporary folder and removed; nothing is committed.

use std::path::Path;
use std::time::Instant;
use vdyn_mat::synthetic::{self, CHANNELS};

const N: usize = 5_000_000;

/// Runs `bin` with `args`: wall time [s], CPU time (user + system) [s], exit code and the
/// child's peak resident memory [MB] (wait4's rusage of that child alone). The child is
/// spawned from this process while it is small: Linux counts the memory of the process a
/// child was spawned from into the child's maximum RSS.
fn process_rss(bin: &Path, args: &[&str]) -> (f64, f64, Option<i32>, f64) {
    use std::process::Stdio;
    let t0 = Instant::now();
    let mut child = std::process::Command::new(bin)
        .args(args)
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .spawn()
        .unwrap();
    let mut status = 0;
    // SAFETY: wait4 writes only into the status and rusage it is given.
    let mut ru: libc::rusage = unsafe { std::mem::zeroed() };
    unsafe { libc::wait4(child.id() as libc::pid_t, &mut status, 0, &mut ru) };
    // Already reaped: std's wait returns at once (ECHILD), and the handle is done.
    let _ = child.wait();
    let s = t0.elapsed().as_secs_f64();
    let code = libc::WIFEXITED(status).then(|| libc::WEXITSTATUS(status));
    (s, cpu(&ru), code, ru.ru_maxrss as f64 * 1024.0 / 1e6)
}

/// User + system time of a rusage [s].
fn cpu(ru: &libc::rusage) -> f64 {
    let t = |v: libc::timeval| v.tv_sec as f64 + v.tv_usec as f64 * 1e-6;
    t(ru.ru_utime) + t(ru.ru_stime)
}

/// CPU time of this thread so far [s].
fn thread_cpu() -> f64 {
    // SAFETY: getrusage writes only into the rusage it is given.
    let mut ru: libc::rusage = unsafe { std::mem::zeroed() };
    unsafe { libc::getrusage(libc::RUSAGE_THREAD, &mut ru) };
    cpu(&ru)
}

fn verdict(ok: bool) -> &'static str {
    if ok {
        "ok"
    } else {
        "OVER BUDGET"
    }
}

/// The process rows of one file: `vdyn inspect` and `--headers-only`.
fn process_rows(bin: &Path, path: &Path, format: &str, channels_mb: f64) {
    let file_mb = std::fs::metadata(path).unwrap().len() as f64 / 1e6;
    let p = path.to_str().unwrap();
    let (s, c, code, rss) = process_rss(bin, &["inspect", p]);
    let ratio = rss / channels_mb;
    println!(
        "| `vdyn inspect` a 5e6-sample `{format}` file (7 channels, {channels_mb:.0} MB of doubles, {file_mb:.0} MB compressed) \
         | {c:.2} s CPU ({s:.2} s wall), peak {rss:.0} MB = {ratio:.2}× the channels | 3 s, 1.2× | process, once (exit {code:?}); CPU = user + system time, peak = maximum RSS, both from wait4's rusage of the child | {} |",
        verdict(c <= 3.0 && ratio <= 1.2 && code == Some(0))
    );
    let (s, c, code, rss) = process_rss(bin, &["inspect", "--headers-only", p]);
    println!(
        "| `vdyn inspect --headers-only` the same file | {c:.3} s CPU ({s:.3} s wall), peak {rss:.0} MB | 50 MB | process, once (exit {code:?}); wait4's rusage | {} |",
        verdict(rss <= 50.0 && code == Some(0))
    );
}

/// `vdyn inspect` of a file whose name names a case of the data folder's vehicle.toml, which
/// has `[sensors]`: the record is corrected to the CG before it is summarised.
fn corrected_row(bin: &Path, data: &Path, path: &Path, format: &str, channels_mb: f64) {
    let (d, p) = (data.to_str().unwrap(), path.to_str().unwrap());
    let (s, c, code, rss) = process_rss(bin, &["inspect", "--data-dir", d, p]);
    let ratio = rss / channels_mb;
    println!(
        "| `vdyn inspect` of the `{format}` file with the bundled `[sensors]` (named for case `unloaded`: corrected to the CG) \
         | {c:.2} s CPU ({s:.2} s wall), peak {rss:.0} MB = {ratio:.2}× the channels | 3 s, 1.3× | process, once (exit {code:?}); as above | {} |",
        verdict(c <= 3.0 && ratio <= 1.3 && code == Some(0))
    );
}

/// `vdyn fit cornering --case unloaded` on the `-v7` file with the bundled `[sensors]`: read,
/// corrected, fitted, the figures drawn and the fit file written.
fn fit_row(bin: &Path, data: &Path, tmp: &Path, channels_mb: f64) {
    let (fits, res) = (tmp.join("fits"), tmp.join("results"));
    let args = [
        "--data-dir",
        data.to_str().unwrap(),
        "--fits-dir",
        fits.to_str().unwrap(),
        "--results-dir",
        res.to_str().unwrap(),
        "fit",
        "cornering",
        "--case",
        "unloaded",
    ];
    let (s, c, code, rss) = process_rss(bin, &args);
    let ratio = rss / channels_mb;
    println!(
        "| `vdyn fit cornering --case unloaded` on the `-v7` file with the bundled `[sensors]` (figures and fit file written) \
         | {c:.2} s CPU ({s:.2} s wall), peak {rss:.0} MB = {ratio:.2}× the channels | 5 s, 1.3× | process, once (exit {code:?}); as above | {} |",
        verdict(c <= 5.0 && ratio <= 1.3 && code == Some(0))
    );
}

/// The reader on this thread, inflate and decode only: run after every process row, as it
/// makes this process large (see `process_rss`).
fn read_row(path: &Path, format: &str, channels_mb: f64) {
    let limits = vdyn_mat::Limits::default();
    let mut times: Vec<(f64, f64)> = (0..3)
        .map(|_| {
            let (t0, c0) = (Instant::now(), thread_cpu());
            let f = vdyn_mat::read_path(path, &limits).unwrap();
            assert_eq!(f.arrays().len(), CHANNELS.len());
            std::hint::black_box(&f);
            (thread_cpu() - c0, t0.elapsed().as_secs_f64())
        })
        .collect();
    times.sort_by(|a, b| a.0.total_cmp(&b.0));
    let (c, s) = times[1];
    let rate = channels_mb / c;
    println!(
        "| inflate + decode of the `{format}` file on one thread (`vdyn_mat::read_path`) | {rate:.0} MB/s ({c:.2} s CPU, {s:.2} s wall) | 200 MB/s | median of 3 by the thread's CPU time (getrusage), MB of channel data per CPU second | {} |",
        verdict(rate >= 200.0)
    );
}

fn main() {
    // The files are written by a child process, so that this one stays small (see
    // `process_rss`).
    if let Ok(dir) = std::env::var("VDYN_BENCH_MAT_WRITE") {
        let dir = Path::new(&dir);
        synthetic::write_v7(&dir.join("steady_state_large_v7.mat"), N).unwrap();
        synthetic::write_v73(&dir.join("steady_state_large_v73.mat"), N, 65_536).unwrap();
        return;
    }
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let bin = root.join("target/release/vdyn");
    let tmp = std::env::temp_dir().join(format!("vdyn-bench-mat-{}", std::process::id()));
    std::fs::create_dir_all(&tmp).unwrap();
    let ok = std::process::Command::new(std::env::current_exe().unwrap())
        .env("VDYN_BENCH_MAT_WRITE", &tmp)
        .status()
        .unwrap();
    assert!(ok.success());
    let channels_mb = (CHANNELS.len() * 8 * N) as f64 / 1e6;
    println!("| stage | measured | budget | how | verdict |");
    println!("|---|---|---|---|---|");
    let files = [
        (tmp.join("steady_state_large_v7.mat"), "-v7"),
        (tmp.join("steady_state_large_v73.mat"), "-v7.3"),
    ];
    for (path, format) in &files {
        process_rows(&bin, path, format, channels_mb);
    }
    // The same files with the bundled [sensors]: moved (not copied) into a data folder.
    let data = tmp.join("with_sensors");
    std::fs::create_dir_all(&data).unwrap();
    for f in ["vehicle.toml", "halfcar.toml", "brush.toml"] {
        std::fs::copy(root.join("data").join(f), data.join(f)).unwrap();
    }
    let mut moved = Vec::new();
    for (path, format) in &files {
        // The -v7 file under the steady-state test's own name, so that `fit cornering` reads it.
        let to = if *format == "-v7" {
            data.join("steady_state_circular_unloaded.mat")
        } else {
            data.join("steady_state_large_v7_3_unloaded.mat")
        };
        std::fs::rename(path, &to).unwrap();
        corrected_row(&bin, &data, &to, format, channels_mb);
        moved.push((to, *format));
    }
    fit_row(&bin, &data, &tmp, channels_mb);
    for (path, format) in &moved {
        read_row(path, format, channels_mb);
    }
    std::fs::remove_dir_all(&tmp).unwrap();
}
