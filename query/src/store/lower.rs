//! The lower layer's storage: which grasps are feasible at each station node, and on which IK
//! branch, packed in chunks of [`CHUNK_NODES`] nodes (table `reach_chunks` of the schema).
//!
//! A chunk holds the nodes `first_node .. first_node + node_count` of one object in two blobs,
//! each a raw DEFLATE stream (RFC 1951, no zlib header):
//! - `grasp_bits` inflates to `node_count` bitsets of `ceil(grasp_count / 8)` bytes each, in node
//!   order; bit `g % 8` (least significant first) of byte `g / 8` is set when grasp `g` is
//!   feasible at the node;
//! - `branches` inflates to one byte per set bit, in node then grasp order: the index of the IK
//!   branch (`kinematics::Branch::index`) used at approach, grasp and lift.
//!
//! Why this form (measured on the eight objects' reach results; `docs/architecture.md`): a row
//! per feasible pair took 46 MB of the database per part with its index; the same facts as these
//! chunks take 0.2–0.6 MB. The bitsets and the branch bytes go in separate streams because each
//! compresses best among its own kind (the branches of neighbouring grasps repeat), and a chunk of
//! 64 nodes keeps nearly all of the gain of one stream per object (el: 263 kB against 222 kB)
//! while a graph of a few nodes inflates only its chunks.

/// Station nodes per chunk (node ids `64 c .. 64 c + 63` form chunk `c`).
pub const CHUNK_NODES: usize = 64;

/// The DEFLATE level of the writer (zlib's 0–9); the reader accepts any.
const LEVEL: u8 = 6;

/// The feasible grasps of one node, ascending by grasp id, each with its IK branch index.
pub type NodeReach = Vec<(u32, u8)>;

/// One encoded chunk (a row of `reach_chunks`): its nodes, the two blobs and the number of
/// feasible pairs in it.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Chunk {
    /// The first node's id.
    pub first_node: u32,
    /// The number of nodes (at most [`CHUNK_NODES`]).
    pub node_count: u32,
    /// The deflated bitsets.
    pub grasp_bits: Vec<u8>,
    /// The deflated branch bytes.
    pub branches: Vec<u8>,
    /// The feasible (node, grasp) pairs in the chunk.
    pub feasible: usize,
}

/// Raw DEFLATE (RFC 1951) of `data` at `level` (zlib's 0–9; zlib-rs through flate2).
fn compress_to_vec(data: &[u8], level: u8) -> Vec<u8> {
    use std::io::Write;
    let mut e = flate2::write::DeflateEncoder::new(
        Vec::with_capacity(data.len() / 4 + 64),
        flate2::Compression::new(level as u32),
    );
    e.write_all(data).expect("writing to a Vec cannot fail");
    e.finish().expect("writing to a Vec cannot fail")
}

/// Inflates a raw DEFLATE stream that must hold at most `limit` bytes: the bytes, or why not
/// (a damaged or truncated stream, or one holding more).
fn inflate_with_limit(data: &[u8], limit: usize) -> Result<Vec<u8>, String> {
    use flate2::{Decompress, FlushDecompress, Status};
    // One byte more than allowed tells a stream that ends at the limit from a longer one.
    let mut out = vec![0u8; limit + 1];
    let mut d = Decompress::new(false);
    match d.decompress(data, &mut out, FlushDecompress::Finish) {
        Ok(Status::StreamEnd) => {
            out.truncate(d.total_out() as usize);
            Ok(out)
        }
        Ok(_) => Err(format!(
            "truncated, or more than {limit} bytes ({} read of {})",
            d.total_in(),
            data.len()
        )),
        Err(e) => Err(e.to_string()),
    }
}

/// Bytes of one node's bitset.
fn row_bytes(grasp_count: usize) -> usize {
    grasp_count.div_ceil(8)
}

/// Encodes the nodes `first_node ..` of one chunk. Each node's list must be ascending by grasp
/// id, without repeats, with ids below `grasp_count` (the graph stage builds them so; checked in
/// debug builds).
pub fn encode_chunk(first_node: u32, nodes: &[NodeReach], grasp_count: usize) -> Chunk {
    debug_assert!(nodes.len() <= CHUNK_NODES);
    let row = row_bytes(grasp_count);
    let mut bits = vec![0u8; row * nodes.len()];
    let mut branches = Vec::new();
    for (n, list) in nodes.iter().enumerate() {
        debug_assert!(list.windows(2).all(|w| w[0].0 < w[1].0));
        for &(g, b) in list {
            debug_assert!((g as usize) < grasp_count);
            bits[n * row + g as usize / 8] |= 1 << (g % 8);
            branches.push(b);
        }
    }
    Chunk {
        first_node,
        node_count: nodes.len() as u32,
        grasp_bits: compress_to_vec(&bits, LEVEL),
        feasible: branches.len(),
        branches: compress_to_vec(&branches, LEVEL),
    }
}

/// Encodes every node of an object (node ids dense from 0), [`CHUNK_NODES`] a chunk; the chunks
/// are compressed on rayon's threads and come in node order.
pub fn encode_nodes(nodes: &[NodeReach], grasp_count: usize) -> Vec<Chunk> {
    use rayon::prelude::*;
    nodes
        .par_chunks(CHUNK_NODES)
        .enumerate()
        .map(|(c, list)| encode_chunk((c * CHUNK_NODES) as u32, list, grasp_count))
        .collect()
}

/// Inserts an object's chunks into `reach_chunks`.
pub fn insert_chunks(
    conn: &rusqlite::Connection,
    object_id: u32,
    chunks: &[Chunk],
) -> rusqlite::Result<()> {
    let mut st = conn.prepare_cached("INSERT INTO reach_chunks VALUES (?1, ?2, ?3, ?4, ?5, ?6)")?;
    for c in chunks {
        st.execute(rusqlite::params![
            object_id,
            c.first_node,
            c.node_count,
            c.feasible as i64,
            c.grasp_bits,
            c.branches
        ])?;
    }
    Ok(())
}

/// Decodes a chunk of `node_count` nodes of an object with `grasp_count` grasps holding
/// `feasible` pairs. Errors say what does not fit: a stream that does not inflate, or inflates to
/// another length than these counts give.
pub fn decode_chunk(
    grasp_bits: &[u8],
    branches: &[u8],
    node_count: usize,
    grasp_count: usize,
    feasible: usize,
) -> Result<Vec<NodeReach>, String> {
    let row = row_bytes(grasp_count);
    let want = row * node_count;
    let bits = inflate_with_limit(grasp_bits, want)
        .map_err(|e| format!("grasp_bits does not inflate ({e})"))?;
    if bits.len() != want {
        return Err(format!(
            "grasp_bits inflates to {} bytes, not {want} ({node_count} nodes of {grasp_count} grasps)",
            bits.len()
        ));
    }
    let branch = inflate_with_limit(branches, feasible)
        .map_err(|e| format!("branches does not inflate ({e})"))?;
    if branch.len() != feasible {
        return Err(format!(
            "branches inflates to {} bytes, not the chunk's {feasible} feasible pairs",
            branch.len()
        ));
    }
    let mut out = Vec::with_capacity(node_count);
    let mut next = 0usize;
    for n in 0..node_count {
        let mut list = Vec::new();
        for (i, &byte) in bits[n * row..(n + 1) * row].iter().enumerate() {
            let mut b = byte;
            while b != 0 {
                let g = i * 8 + b.trailing_zeros() as usize;
                if g >= grasp_count {
                    return Err(format!(
                        "node {n} of the chunk: bit of grasp {g} set ({grasp_count} grasps)"
                    ));
                }
                let Some(&br) = branch.get(next) else {
                    return Err(format!(
                        "more set bits than the chunk's {feasible} feasible pairs"
                    ));
                };
                list.push((g as u32, br));
                next += 1;
                b &= b - 1;
            }
        }
        out.push(list);
    }
    if next != feasible {
        return Err(format!(
            "{next} set bits, not the chunk's {feasible} feasible pairs"
        ));
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::rng::SplitMix64;

    fn random_nodes(rng: &mut SplitMix64, n: usize, grasps: usize, density: f64) -> Vec<NodeReach> {
        (0..n)
            .map(|_| {
                let mut list = Vec::new();
                for g in 0..grasps as u32 {
                    if rng.next_f64() < density {
                        list.push((g, (rng.next_u64() % 8) as u8));
                    }
                }
                list
            })
            .collect()
    }

    #[test]
    fn chunks_decode_to_what_was_encoded() {
        let mut rng = SplitMix64::new(11);
        for case in 0..300 {
            let n = 1 + case % CHUNK_NODES;
            let grasps = 1 + (rng.next_u64() % 700) as usize;
            let density = [0.0, 0.01, 0.3, 0.9, 1.0][case % 5];
            let nodes = random_nodes(&mut rng, n, grasps, density);
            let c = encode_chunk(0, &nodes, grasps);
            let total: usize = nodes.iter().map(Vec::len).sum();
            assert_eq!(c.feasible, total);
            let back = decode_chunk(&c.grasp_bits, &c.branches, n, grasps, c.feasible).unwrap();
            assert_eq!(back, nodes, "case {case}: {n} nodes, {grasps} grasps");
        }
    }

    /// The streams are plain DEFLATE: another implementation (miniz_oxide) reads what the
    /// writer wrote, and the reader reads what that one writes (databases written with it).
    #[test]
    fn chunks_are_deflate_that_another_implementation_reads_and_writes() {
        let mut rng = SplitMix64::new(12);
        for case in 0..60 {
            let n = 1 + case % CHUNK_NODES;
            let grasps = 1 + (rng.next_u64() % 1200) as usize;
            let nodes = random_nodes(&mut rng, n, grasps, [0.05, 0.5, 0.95][case % 3]);
            let c = encode_chunk(0, &nodes, grasps);
            let theirs = |d: &[u8]| miniz_oxide::inflate::decompress_to_vec(d).unwrap();
            let bits = theirs(&c.grasp_bits);
            assert_eq!(bits.len(), grasps.div_ceil(8) * n);
            assert_eq!(theirs(&c.branches).len(), c.feasible);
            let level = (case % 10) as u8;
            let back = decode_chunk(
                &miniz_oxide::deflate::compress_to_vec(&bits, level),
                &miniz_oxide::deflate::compress_to_vec(&theirs(&c.branches), level),
                n,
                grasps,
                c.feasible,
            )
            .unwrap();
            assert_eq!(back, nodes, "case {case}");
        }
    }

    #[test]
    fn a_chunk_that_does_not_fit_its_counts_is_refused() {
        let mut rng = SplitMix64::new(5);
        let nodes = random_nodes(&mut rng, 10, 100, 0.4);
        let c = encode_chunk(0, &nodes, 100);
        let e = decode_chunk(&c.grasp_bits, &c.branches, 11, 100, c.feasible).unwrap_err();
        assert!(e.contains("not 143"), "{e}");
        let e = decode_chunk(&c.grasp_bits, &c.branches, 10, 100, c.feasible + 1).unwrap_err();
        assert!(e.contains("feasible"), "{e}");
        let e = decode_chunk(&c.branches, &c.grasp_bits, 10, 100, c.feasible).unwrap_err();
        assert!(e.contains("inflate"), "{e}");
        // A stream holding more than the counts allow, and a truncated one.
        let e = decode_chunk(&c.grasp_bits, &c.branches, 9, 100, c.feasible).unwrap_err();
        assert!(e.contains("grasp_bits does not inflate"), "{e}");
        let cut = &c.grasp_bits[..c.grasp_bits.len() / 2];
        let e = decode_chunk(cut, &c.branches, 10, 100, c.feasible).unwrap_err();
        assert!(e.contains("grasp_bits does not inflate"), "{e}");
        // A bit past the last grasp: 100 grasps fill 13 bytes, bits 100..104 must be clear.
        let mut bits = vec![0u8; 13];
        bits[12] = 0x80;
        let c = Chunk {
            first_node: 0,
            node_count: 1,
            grasp_bits: compress_to_vec(&bits, 6),
            branches: compress_to_vec(&[3], 6),
            feasible: 1,
        };
        let e = decode_chunk(&c.grasp_bits, &c.branches, 1, 100, 1).unwrap_err();
        assert!(e.contains("grasp 103"), "{e}");
    }
}
