//! The streaming reader against the whole-file one, and listings that read no data:
//! counted reads of Level 5 files with structs (plain and compressed) and of HDF5 files
//! (contiguous and chunked).

use crate::hdf5::FileSource;
use crate::{encode, level5, read, read_open, scan_open, Limits, MatArray, MatFile};
use std::io::{Read, Seek, SeekFrom, Write};

/// Bytes in memory whose reads are counted.
struct Counting {
    inner: std::io::Cursor<Vec<u8>>,
    read: u64,
}

impl Read for Counting {
    fn read(&mut self, buf: &mut [u8]) -> std::io::Result<usize> {
        let n = self.inner.read(buf)?;
        self.read += n as u64;
        Ok(n)
    }
}

impl Seek for Counting {
    fn seek(&mut self, to: SeekFrom) -> std::io::Result<u64> {
        self.inner.seek(to)
    }
}

fn element(ty: u32, data: &[u8]) -> Vec<u8> {
    let mut v = ty.to_le_bytes().to_vec();
    v.extend((data.len() as u32).to_le_bytes());
    v.extend(data);
    v.resize(v.len() + (8 - data.len() % 8) % 8, 0);
    v
}

/// A miMATRIX element of a double column (`name` may be empty, as a struct field's is).
fn column(name: &str, x: &[f64]) -> Vec<u8> {
    let mut body = element(6, &[6, 0, 0, 0, 0, 0, 0, 0]);
    let dims: Vec<u8> = [x.len() as i32, 1]
        .iter()
        .flat_map(|d| d.to_le_bytes())
        .collect();
    body.extend(element(5, &dims));
    body.extend(element(1, name.as_bytes()));
    let raw: Vec<u8> = x.iter().flat_map(|v| v.to_le_bytes()).collect();
    body.extend(element(9, &raw));
    element(14, &body)
}

/// A miMATRIX element of a 1×1 struct with double column fields.
fn structure(name: &str, fields: &[(&str, Vec<f64>)]) -> Vec<u8> {
    let mut body = element(6, &[2, 0, 0, 0, 0, 0, 0, 0]);
    let dims: Vec<u8> = [1i32, 1].iter().flat_map(|d| d.to_le_bytes()).collect();
    body.extend(element(5, &dims));
    body.extend(element(1, name.as_bytes()));
    body.extend(element(5, &32i32.to_le_bytes()));
    let mut names = Vec::new();
    for (f, _) in fields {
        let mut n = f.as_bytes().to_vec();
        n.resize(32, 0);
        names.extend(n);
    }
    body.extend(element(1, &names));
    for (_, x) in fields {
        body.extend(column("", x));
    }
    element(14, &body)
}

fn compressed(matrix: &[u8]) -> Vec<u8> {
    let mut z = flate2::write::ZlibEncoder::new(Vec::new(), flate2::Compression::fast());
    z.write_all(matrix).unwrap();
    let packed = z.finish().unwrap();
    let mut v = 15u32.to_le_bytes().to_vec();
    v.extend((packed.len() as u32).to_le_bytes());
    v.extend(packed);
    v
}

fn file(elements: &[Vec<u8>]) -> Vec<u8> {
    let mut b = encode(&[], "stream test");
    for e in elements {
        b.extend(e);
    }
    b
}

const N: usize = 100_000;

fn channels() -> Vec<(&'static str, Vec<f64>)> {
    let t: Vec<f64> = (0..N).map(|i| i as f64 * 0.01).collect();
    let ay: Vec<f64> = t.iter().map(|t| (0.3 * t).sin()).collect();
    vec![("t", t), ("ay", ay)]
}

fn on_disk(bytes: &[u8]) -> (tempfile_dir::Dir, std::fs::File) {
    let d = tempfile_dir::Dir::new();
    let p = d.0.join("f.mat");
    std::fs::write(&p, bytes).unwrap();
    let f = std::fs::File::open(&p).unwrap();
    (d, f)
}

/// A temporary folder removed on drop (the crate has no tempfile dependency).
mod tempfile_dir {
    pub struct Dir(pub std::path::PathBuf);
    impl Dir {
        pub fn new() -> Self {
            use std::sync::atomic::{AtomicU32, Ordering};
            static K: AtomicU32 = AtomicU32::new(0);
            let k = K.fetch_add(1, Ordering::Relaxed);
            let p =
                std::env::temp_dir().join(format!("vdyn-mat-stream-{}-{k}", std::process::id()));
            std::fs::create_dir_all(&p).unwrap();
            Dir(p)
        }
    }
    impl Drop for Dir {
        fn drop(&mut self) {
            let _ = std::fs::remove_dir_all(&self.0);
        }
    }
}

fn same(a: &MatFile, b: &MatFile) {
    assert_eq!(a.vars, b.vars);
    assert_eq!(a.arrays(), b.arrays());
}

#[test]
fn a_listing_of_a_plain_struct_reads_its_headers_and_seeks_past_the_data() {
    let ch = channels();
    let bytes = file(&[structure("meas", &ch), column("run", &vec![1.0; N])]);
    let data_bytes = (3 * 8 * N) as u64;
    assert!(bytes.len() as u64 > data_bytes);
    let mut c = Counting {
        inner: std::io::Cursor::new(bytes.clone()),
        read: 0,
    };
    let listed = level5::read_from(&mut c, bytes.len() as u64, false, &Limits::default()).unwrap();
    let names: Vec<&str> = listed.iter().map(|s| s.info.name.as_str()).collect();
    assert_eq!(names, ["meas", "meas.t", "meas.ay", "run"]);
    assert_eq!(listed[1].info.dims, [N, 1]);
    assert!(listed.iter().all(|s| s.data.is_none()));
    // Headers only: the 128-byte header and a few hundred bytes per variable.
    assert!(c.read < 2048, "{} bytes read", c.read);
    // The full read reads each byte once.
    let mut c = Counting {
        inner: std::io::Cursor::new(bytes.clone()),
        read: 0,
    };
    let all = level5::read_from(&mut c, bytes.len() as u64, true, &Limits::default()).unwrap();
    assert!(
        c.read <= bytes.len() as u64,
        "{} of {}",
        c.read,
        bytes.len()
    );
    let f = MatFile::from_scanned(all);
    assert_eq!(f.get("meas.ay").unwrap().data, ch[1].1);
    assert_eq!(f.get("run").unwrap().data, vec![1.0; N]);
}

#[test]
fn the_streaming_reader_reads_what_the_whole_file_reader_reads() {
    let ch = channels();
    let plain = file(&[structure("meas", &ch), column("run", &vec![2.0; N])]);
    let packed = file(&[
        compressed(&structure("meas", &ch)),
        compressed(&column("run", &vec![2.0; N])),
    ]);
    for bytes in [plain, packed] {
        let whole = read(&bytes, &Limits::default()).unwrap();
        assert_eq!(whole.get("meas.t").unwrap().data, ch[0].1);
        let (_d, f) = on_disk(&bytes);
        same(&read_open(f, &Limits::default()).unwrap(), &whole);
        let (_d, f) = on_disk(&bytes);
        assert_eq!(scan_open(f, &Limits::default()).unwrap(), whole.vars);
    }
}

#[test]
fn a_compressed_struct_is_listed_by_inflating_it_without_keeping_its_data() {
    let ch = channels();
    let bytes = file(&[compressed(&structure("meas", &ch))]);
    let listed = level5::read(&bytes, false, &Limits::default()).unwrap();
    assert_eq!(listed.len(), 3);
    assert!(listed.iter().all(|s| s.data.is_none()));
    // Its data is inflated to reach the headers: a struct cut short is refused.
    let cut = &bytes[..bytes.len() - 64];
    assert!(matches!(
        level5::read(cut, false, &Limits::default()),
        Err(crate::Error::Truncated { .. })
    ));
    // A compressed plain variable is inflated only as far as its header.
    let col = file(&[compressed(&column("t", &ch[0].1))]);
    let cut = &col[..200];
    let listed = level5::read(cut, false, &Limits::default());
    assert!(listed.is_err(), "the element runs past the end of the file");
}

fn hdf5_file(chunked: bool) -> Vec<u8> {
    let ch = channels();
    let mut b = hdf5_pure::FileBuilder::new();
    for (name, x) in &ch {
        let d = b.create_dataset(name);
        d.with_f64_data(x).with_shape(&[1, N as u64]);
        if chunked {
            d.with_chunks(&[1, 4096]).with_deflate(4);
        }
    }
    b.finish().unwrap()
}

#[test]
fn hdf5_files_stream_into_the_same_channels_and_list_without_their_data() {
    let ch = channels();
    for chunked in [false, true] {
        let bytes = hdf5_file(chunked);
        let whole = read(&bytes, &Limits::default()).unwrap();
        assert_eq!(whole.get("t").unwrap().data, ch[0].1, "chunked {chunked}");
        assert_eq!(whole.get("t").unwrap().dims, [N, 1]);
        let (_d, f) = on_disk(&bytes);
        same(&read_open(f, &Limits::default()).unwrap(), &whole);
        // Listing: the metadata only, far less than one channel's data.
        let (_d, f) = on_disk(&bytes);
        let len = f.metadata().unwrap().len();
        let source = std::sync::Arc::new(FileSource::new(f, len));
        let listed =
            crate::hdf5::read_source(std::sync::Arc::clone(&source), false, &Limits::default())
                .unwrap();
        assert_eq!(listed.len(), 2);
        assert!(listed.iter().all(|s| s.data.is_none()));
        let read = source.bytes_read();
        assert!(
            read < 64 * 1024,
            "chunked {chunked}: {read} bytes of {len} read"
        );
        // The full read of a contiguous file reads each byte of data once.
        let (_d, f) = on_disk(&bytes);
        let source = std::sync::Arc::new(FileSource::new(f, len));
        crate::hdf5::read_source(std::sync::Arc::clone(&source), true, &Limits::default()).unwrap();
        if !chunked {
            assert!(
                source.bytes_read() < len + 64 * 1024,
                "{} of {len}",
                source.bytes_read()
            );
        }
    }
    // The writer's own check: a file written by encode reads back the same way.
    let m = MatArray::column("x", vec![1.5; 10]);
    let (_d, f) = on_disk(&encode(std::slice::from_ref(&m), "x"));
    assert_eq!(
        read_open(f, &Limits::default()).unwrap().get("x").unwrap(),
        &m
    );
}

#[test]
fn a_matlab_v73_sparse_run_is_listed_and_refused_as_sparse() {
    // MATLAB's -v7.3 sparse: a group with MATLAB_class and MATLAB_sparse (its rows) holding
    // the nonzeros (`data`), their rows (`ir`) and the column pointers (`jc`).
    let n = 100u64;
    let mut b = hdf5_pure::FileBuilder::new();
    b.create_dataset("t")
        .with_f64_data(&vec![0.5; n as usize])
        .with_shape(&[1, n])
        .set_attr(
            "MATLAB_class",
            hdf5_pure::AttrValue::AsciiString("double".into()),
        );
    let mut g = b.create_group("run");
    g.create_dataset("data").with_f64_data(&[1.0, 2.0]);
    g.create_dataset("ir").with_i64_data(&[10, 20]);
    g.create_dataset("jc").with_i64_data(&[0, 2]);
    g.set_attr(
        "MATLAB_class",
        hdf5_pure::AttrValue::AsciiString("double".into()),
    );
    g.set_attr("MATLAB_sparse", hdf5_pure::AttrValue::I64(n as i64));
    b.add_group(g.finish());
    let bytes = b.finish().unwrap();
    let (_d, f) = on_disk(&bytes);
    let vars = scan_open(f, &Limits::default()).unwrap();
    let run = vars.iter().find(|v| v.name == "run").unwrap();
    assert_eq!(run.class.name(), "sparse");
    assert_eq!(run.dims, [n as usize, 1]);
    let (_d, f) = on_disk(&bytes);
    let file = read_open(f, &Limits::default()).unwrap();
    let e = file.get("run").unwrap_err().to_string();
    assert!(e.contains("sparse") && !e.contains("struct"), "{e}");
}
