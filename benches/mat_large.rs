//! Reading a large MAT file (run with `cargo bench --bench mat_large`, after
//! `cargo build --release`): a 5-million-sample steady-state record of seven double
//! channels (280 MB of channel data), written here as a compressed `-v7` Level 5 file as
//! MATLAB and Octave write it (each variable one zlib stream, level 6), then
//!
//! - `vdyn inspect` on it as a process (read, validated and summarised): wall time and peak
//!   resident memory, the latter from `wait4`'s rusage of that child alone (its maximum RSS,
//!   what `/usr/bin/time -v` reports), against 1.3× the channels' bytes;
//! - `vdyn inspect --headers-only` the same way, against 50 MB;
//! - the reader in this process on one thread (`vdyn_mat::read_path`): inflate and decode
//!   throughput in MB of channel data per second, against 200 MB/s.
//!
//! The file is generated in a temporary folder and removed; nothing is committed.

use std::io::Write;
use std::path::Path;
use std::time::Instant;

const N: usize = 5_000_000;
const CHANNELS: [&str; 7] = ["t", "vx", "ay", "r", "delta_s", "beta", "run"];

fn element(ty: u32, data: &[u8]) -> Vec<u8> {
    let mut b = ty.to_le_bytes().to_vec();
    b.extend_from_slice(&(data.len() as u32).to_le_bytes());
    b.extend_from_slice(data);
    b.resize(b.len() + (8 - data.len() % 8) % 8, 0);
    b
}

/// Sample `i` of a channel: the proving ground's steady-state idea at 100 Hz (t = 0.01·i,
/// 15 runs of 20 s cycling, vx about 12 m/s, r a slow sine with a little ripple, a_y = vx·r,
/// delta_s from an understeering gain), so that the record passes vdyn's validation.
fn sample(name: &str, i: usize) -> f64 {
    let t = i as f64 * 0.01;
    let vx = 12.0 + 0.01 * t.sin();
    let r = 0.3 * (0.05 * t).sin() + 0.001 * (7.0 * t).cos();
    match name {
        "t" => t,
        "vx" => vx,
        "ay" => vx * r,
        "r" => r,
        "delta_s" => 17.0 * 2.5 * r / vx,
        "beta" => 0.01 * (0.05 * t).sin(),
        _ => ((t / 20.0).floor() % 15.0).max(0.0),
    }
}

/// One compressed variable, streamed through zlib a megabyte at a time.
fn compressed_column(name: &str) -> Vec<u8> {
    let mut body = element(6, &[6, 0, 0, 0, 0, 0, 0, 0]);
    let dims: Vec<u8> = [N as i32, 1].iter().flat_map(|d| d.to_le_bytes()).collect();
    body.extend(element(5, &dims));
    body.extend(element(1, name.as_bytes()));
    let mut z = flate2::write::ZlibEncoder::new(Vec::new(), flate2::Compression::new(6));
    let total = body.len() + 8 + 8 * N;
    z.write_all(&14u32.to_le_bytes()).unwrap();
    z.write_all(&(total as u32).to_le_bytes()).unwrap();
    z.write_all(&body).unwrap();
    z.write_all(&9u32.to_le_bytes()).unwrap();
    z.write_all(&((8 * N) as u32).to_le_bytes()).unwrap();
    let mut buf = Vec::with_capacity(1 << 20);
    for i in 0..N {
        buf.extend_from_slice(&sample(name, i).to_le_bytes());
        if buf.len() == buf.capacity() {
            z.write_all(&buf).unwrap();
            buf.clear();
        }
    }
    z.write_all(&buf).unwrap();
    let data = z.finish().unwrap();
    let mut out = 15u32.to_le_bytes().to_vec();
    out.extend_from_slice(&(data.len() as u32).to_le_bytes());
    out.extend(data);
    out
}

fn write_file(path: &Path) {
    let mut f = std::io::BufWriter::new(std::fs::File::create(path).unwrap());
    let mut h = b"MATLAB 5.0 MAT-file, vdyn bench: 5e6-sample steady-state record".to_vec();
    h.resize(116, b' ');
    h.extend_from_slice(&[0; 8]);
    h.extend_from_slice(&0x0100u16.to_le_bytes());
    h.extend_from_slice(b"IM");
    f.write_all(&h).unwrap();
    for c in CHANNELS {
        f.write_all(&compressed_column(c)).unwrap();
    }
    f.flush().unwrap();
}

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

fn main() {
    // The file is written by a child process, so that this one stays small (see
    // `process_rss`).
    if let Ok(p) = std::env::var("VDYN_BENCH_MAT_WRITE") {
        write_file(Path::new(&p));
        return;
    }
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let bin = root.join("target/release/vdyn");
    let tmp = std::env::temp_dir().join(format!("vdyn-bench-mat-{}", std::process::id()));
    std::fs::create_dir_all(&tmp).unwrap();
    let path = tmp.join("steady_state_large_v7.mat");
    let ok = std::process::Command::new(std::env::current_exe().unwrap())
        .env("VDYN_BENCH_MAT_WRITE", &path)
        .status()
        .unwrap();
    assert!(ok.success());
    let file_mb = std::fs::metadata(&path).unwrap().len() as f64 / 1e6;
    let channels_mb = (CHANNELS.len() * 8 * N) as f64 / 1e6;
    let p = path.to_str().unwrap();
    println!("| stage | measured | budget | how | verdict |");
    println!("|---|---|---|---|---|");

    let (s, c, code, rss) = process_rss(&bin, &["inspect", p]);
    let ratio = rss / channels_mb;
    println!(
        "| `vdyn inspect` a 5e6-sample `-v7` file (7 channels, {channels_mb:.0} MB of doubles, {file_mb:.0} MB compressed) | {c:.2} s CPU ({s:.2} s wall), peak {rss:.0} MB = {ratio:.2}× the channels | 3 s, 1.3× | process, once (exit {code:?}); CPU = user + system time, peak = maximum RSS, both from wait4's rusage of the child | {} |",
        verdict(c <= 3.0 && ratio <= 1.3 && code == Some(0))
    );
    let (s, c, code, rss) = process_rss(&bin, &["inspect", "--headers-only", p]);
    println!(
        "| `vdyn inspect --headers-only` the same file | {c:.3} s CPU ({s:.3} s wall), peak {rss:.0} MB | 50 MB | process, once (exit {code:?}); wait4's rusage | {} |",
        verdict(rss <= 50.0 && code == Some(0))
    );

    // In this process, on this thread: inflate and decode only.
    let limits = vdyn_mat::Limits::default();
    let mut times: Vec<(f64, f64)> = (0..3)
        .map(|_| {
            let (t0, c0) = (Instant::now(), thread_cpu());
            let f = vdyn_mat::read_path(&path, &limits).unwrap();
            assert_eq!(f.arrays().len(), CHANNELS.len());
            std::hint::black_box(&f);
            (thread_cpu() - c0, t0.elapsed().as_secs_f64())
        })
        .collect();
    times.sort_by(|a, b| a.0.total_cmp(&b.0));
    let (c, s) = times[1];
    let rate = channels_mb / c;
    println!(
        "| inflate + decode of the same file on one thread (`vdyn_mat::read_path`) | {rate:.0} MB/s ({c:.2} s CPU, {s:.2} s wall) | 200 MB/s | median of 3 by the thread's CPU time (getrusage), MB of channel data per CPU second | {} |",
        verdict(rate >= 200.0)
    );
    std::fs::remove_dir_all(&tmp).unwrap();
}
