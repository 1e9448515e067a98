//! Chunked HDF5 datasets (MATLAB's `-v7.3`: every variable chunked and deflated) read chunk
//! by chunk into their final vector, so that a dataset's stored bytes are never held beside
//! its values: one chunk's stored bytes and one chunk's decoded bytes are the only buffers.
//!
//! Read here: datasets of rank 1 or 2 in a standard numeric type (see [`super::plain_type`])
//! whose filter pipeline holds only deflate (HDF5 filter 1, a zlib stream per chunk) and
//! shuffle (filter 2, the bytes of each element regrouped by significance), with every chunk
//! of the grid allocated. A chunk's filter mask skips the filters it names, as HDF5 does.
//! Anything else (other filters, unallocated chunks and their fill values, higher ranks, a
//! chunk index `hdf5-pure` cannot enumerate) is left to `hdf5-pure`'s whole-dataset read.
//!
//! HDF5 is row-major: element (i, j) of a dataset of shape [R, C] is value i·C + j, the order
//! MATLAB's column-major values have once the dimensions are reversed (see [`super`]).

use super::{corrupt, plain_type, Walk};
use crate::error::Result;

const DEFLATE: u16 = 1;
const SHUFFLE: u16 = 2;

impl Walk {
    /// The values of a chunked dataset read chunk by chunk into a vector of `numel` values;
    /// None: the file is not read from disk or the dataset is outside what this reads.
    pub(super) fn chunked(
        &self,
        ds: &hdf5_pure::Dataset,
        numel: usize,
    ) -> Result<Option<Vec<f64>>> {
        let Some(source) = &self.source else {
            return Ok(None);
        };
        let Some((ty, big)) = plain_type(&ds.datatype().map_err(corrupt)?) else {
            return Ok(None);
        };
        let hdf5_pure::Layout::Chunked { chunk_shape, .. } = ds.layout().map_err(corrupt)? else {
            return Ok(None);
        };
        let filters = ds.filters();
        if filters.iter().any(|&f| f != DEFLATE && f != SHUFFLE) {
            return Ok(None);
        }
        let shape = ds.shape().map_err(corrupt)?;
        let Some(grid) = Grid::new(&shape, &chunk_shape) else {
            return Ok(None);
        };
        if grid.rows.checked_mul(grid.cols) != Some(numel) {
            return Ok(None);
        }
        let Ok(mut chunks) = ds.chunks() else {
            return Ok(None);
        };
        chunks.sort_by(|a, b| a.offset.cmp(&b.offset));
        chunks.dedup_by(|a, b| a.offset == b.offset);
        if chunks.len() != grid.count() {
            return Ok(None);
        }
        // A chunk larger than the dataset (declared for growth) is left to `hdf5-pure`: the
        // buffers here are bounded by the dataset's budgeted size.
        if grid
            .chunk_rows
            .checked_mul(grid.chunk_cols)
            .is_none_or(|c| c > numel)
        {
            return Ok(None);
        }
        let width = crate::level5::width_of(ty).unwrap_or(8);
        let raw_len = grid
            .chunk_rows
            .checked_mul(grid.chunk_cols)
            .and_then(|n| n.checked_mul(width))
            .ok_or_else(|| corrupt("chunk size overflows"))?;
        let mut out = vec![0.0; numel];
        let mut stored = Vec::new();
        let mut raw = Vec::with_capacity(raw_len);
        let mut scratch = Vec::with_capacity(raw_len);
        let mut values = Vec::with_capacity(raw_len / width);
        for c in &chunks {
            let (r0, c0) = grid.origin(&c.offset).ok_or_else(|| {
                corrupt(format!("chunk at {:?} lies outside the dataset", c.offset))
            })?;
            // A deflated chunk is at most a little larger than its data (stored blocks).
            let cap = raw_len as u64 + raw_len as u64 / 8 + 1024;
            if c.storage_size > cap {
                return Err(corrupt(format!(
                    "chunk at {:?} stores {} bytes for {raw_len}",
                    c.offset, c.storage_size
                )));
            }
            stored.resize(c.storage_size as usize, 0);
            hdf5_pure::Source::read_at(&**source, c.address, &mut stored).map_err(corrupt)?;
            let applied = |i: usize| i >= 32 || (c.filter_mask >> i) & 1 == 0;
            // Which buffer holds the chunk as decoded so far: its stored bytes or `raw`.
            let mut decoded = false;
            for (i, &f) in filters.iter().enumerate().rev() {
                if !applied(i) {
                    continue;
                }
                let input: &[u8] = if decoded { &raw } else { &stored };
                if f == DEFLATE {
                    inflate(input, raw_len, &mut scratch)?;
                } else {
                    unshuffle(input, width, &mut scratch)?;
                }
                std::mem::swap(&mut scratch, &mut raw);
                decoded = true;
            }
            let data: &[u8] = if decoded { &raw } else { &stored };
            if data.len() != raw_len {
                return Err(corrupt(format!(
                    "chunk at {:?} holds {} bytes, not {raw_len}",
                    c.offset,
                    data.len()
                )));
            }
            values.clear();
            crate::level5::decode_into(ty, big, data, &mut values);
            grid.place(&values, r0, c0, &mut out);
        }
        Ok(Some(out))
    }
}

/// A dataset of `rows`×`cols` (rank 1: one row) in chunks of `chunk_rows`×`chunk_cols`.
struct Grid {
    rows: usize,
    cols: usize,
    chunk_rows: usize,
    chunk_cols: usize,
}

impl Grid {
    fn new(shape: &[u64], chunk: &[u64]) -> Option<Grid> {
        let u = |v: u64| usize::try_from(v).ok();
        let g = match (shape, chunk) {
            ([n], [c]) => Grid {
                rows: 1,
                cols: u(*n)?,
                chunk_rows: 1,
                chunk_cols: u(*c)?,
            },
            ([r, n], [cr, cc]) => Grid {
                rows: u(*r)?,
                cols: u(*n)?,
                chunk_rows: u(*cr)?,
                chunk_cols: u(*cc)?,
            },
            _ => return None,
        };
        (g.chunk_rows > 0 && g.chunk_cols > 0 && g.rows > 0 && g.cols > 0).then_some(g)
    }

    /// Chunks in the grid.
    fn count(&self) -> usize {
        self.rows.div_ceil(self.chunk_rows) * self.cols.div_ceil(self.chunk_cols)
    }

    /// The first row and column of the chunk at `offset` (on the grid, inside the dataset).
    fn origin(&self, offset: &[u64]) -> Option<(usize, usize)> {
        let (r, c) = match offset {
            [c] => (0, usize::try_from(*c).ok()?),
            [r, c] => (usize::try_from(*r).ok()?, usize::try_from(*c).ok()?),
            _ => return None,
        };
        let on_grid = r.is_multiple_of(self.chunk_rows) && c.is_multiple_of(self.chunk_cols);
        (on_grid && r < self.rows && c < self.cols).then_some((r, c))
    }

    /// Copies a chunk's values (row-major, full chunk size) into `out`, clipped at the
    /// dataset's edges.
    fn place(&self, values: &[f64], r0: usize, c0: usize, out: &mut [f64]) {
        let n = self.chunk_cols.min(self.cols - c0);
        for i in 0..self.chunk_rows.min(self.rows - r0) {
            let from = &values[i * self.chunk_cols..i * self.chunk_cols + n];
            let at = (r0 + i) * self.cols + c0;
            out[at..at + n].copy_from_slice(from);
        }
    }
}

/// Inflates one zlib stream into `raw`, which it must fill to exactly `want` bytes.
fn inflate(stored: &[u8], want: usize, raw: &mut Vec<u8>) -> Result<()> {
    raw.resize(want, 0);
    let mut z = flate2::Decompress::new(true);
    let status = z
        .decompress(stored, raw, flate2::FlushDecompress::Finish)
        .map_err(|e| corrupt(format!("a deflated chunk does not inflate: {e}")))?;
    if status != flate2::Status::StreamEnd || z.total_out() as usize != want {
        return Err(corrupt(format!(
            "a deflated chunk inflates to {} bytes, not {want}",
            z.total_out()
        )));
    }
    Ok(())
}

/// Undoes HDF5's shuffle filter: byte k of every element was stored in the k-th block of
/// `data.len() / width` bytes.
fn unshuffle(data: &[u8], width: usize, out: &mut Vec<u8>) -> Result<()> {
    if !data.len().is_multiple_of(width) {
        return Err(corrupt("a shuffled chunk is not whole elements"));
    }
    let n = data.len() / width;
    out.resize(data.len(), 0);
    for k in 0..width {
        for (e, &b) in data[k * n..(k + 1) * n].iter().enumerate() {
            out[e * width + k] = b;
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::super::{FileSource, Shared, Walk};
    use crate::limits::{Budget, Limits};
    use std::sync::Arc;

    /// Every dataset of the HDF5 file at `path` (behind its userblock, if any) read chunk by
    /// chunk and by `hdf5-pure`'s `read_f64`: the same bits. Returns how many datasets were
    /// read chunk by chunk.
    fn compare(path: &std::path::Path) -> usize {
        let f = std::fs::File::open(path).unwrap();
        let len = f.metadata().unwrap().len();
        let source = Arc::new(FileSource::new(f, len));
        let file = hdf5_pure::File::from_source(Shared(Arc::clone(&source))).unwrap();
        let w = Walk {
            data: true,
            budget: Budget::new(&Limits::default()),
            source: Some(source),
        };
        let mut read = 0;
        let mut groups = vec![file.root()];
        while let Some(g) = groups.pop() {
            for name in g.datasets().unwrap() {
                let ds = g.dataset(&name).unwrap();
                let Ok(whole) = ds.read_f64() else { continue };
                if let Some(v) = w.chunked(&ds, whole.len()).unwrap() {
                    let bits = |x: &[f64]| x.iter().map(|v| v.to_bits()).collect::<Vec<_>>();
                    assert_eq!(bits(&v), bits(&whole), "{} {name}", path.display());
                    read += 1;
                }
            }
            for name in g.groups().unwrap() {
                groups.push(g.group(&name).unwrap());
            }
        }
        read
    }

    #[test]
    fn the_committed_v73_fixtures_read_chunk_by_chunk_to_the_bits_of_read_f64() {
        let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../tests/fixtures");
        // h5py's chunked, gzip-compressed channels: six each (t, vx, ay, r, delta_s, beta).
        for f in ["Jturn_v73.mat", "Jturn_struct_v73.mat"] {
            assert_eq!(compare(&dir.join("matlab").join(f)), 6, "{f}");
        }
        // Octave's contiguous datasets are not chunked: none read here, none refused.
        for f in ["ss_hdf5.h5", "ss_types.h5", "ss_struct.h5"] {
            assert_eq!(compare(&dir.join("octave").join(f)), 0, "{f}");
        }
    }

    #[test]
    fn multi_chunk_files_with_edges_shuffle_and_integers_read_to_the_bits_of_read_f64() {
        let n = 10_007;
        let x: Vec<f64> = (0..n)
            .map(|i| (i as f64 * 0.013).sin() * 1e3 + 0.1)
            .collect();
        let k: Vec<i16> = (0..n).map(|i| (i % 6000) as i16 - 3000).collect();
        let mut b = hdf5_pure::FileBuilder::new();
        b.create_dataset("deflate")
            .with_f64_data(&x)
            .with_shape(&[1, n as u64])
            .with_chunks(&[1, 1000])
            .with_deflate(6);
        b.create_dataset("shuffle_deflate")
            .with_f64_data(&x)
            .with_shape(&[1, n as u64])
            .with_chunks(&[1, 999])
            .with_shuffle()
            .with_deflate(1);
        b.create_dataset("plain_chunks")
            .with_f64_data(&x)
            .with_shape(&[n as u64])
            .with_chunks(&[2048]);
        b.create_dataset("matrix")
            .with_f64_data(&x[..3 * 3000])
            .with_shape(&[3, 3000])
            .with_chunks(&[2, 700])
            .with_deflate(4);
        b.create_dataset("int16")
            .with_i16_data(&k)
            .with_shape(&[1, n as u64])
            .with_chunks(&[1, 1500])
            .with_shuffle()
            .with_deflate(9);
        let dir = std::env::temp_dir().join(format!("vdyn-mat-chunked-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let p = dir.join("chunks.h5");
        std::fs::write(&p, b.finish().unwrap()).unwrap();
        let read = compare(&p);
        std::fs::remove_dir_all(&dir).unwrap();
        assert_eq!(read, 5);
    }
}
