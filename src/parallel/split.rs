//! Which force chunks each rank computes: contiguous chunk ranges, balanced by pair count.

use std::ops::Range;

/// One contiguous range of force chunks per rank, in rank order, covering every chunk.
#[derive(Debug, Clone, PartialEq)]
pub struct ChunkSplit {
    pub chunks: Vec<Range<usize>>,
    /// Particles per chunk (`NeighList::chunk`) and the particle count.
    chunk: usize,
    n: usize,
}

impl ChunkSplit {
    /// Split the chunks of `n` particles (`chunk` per chunk; the pairs of particle i are
    /// `offsets[i]..offsets[i + 1]`) over `ranks`: rank r starts at the first chunk with at least
    /// r/ranks of all pairs before it. Integer arithmetic on the list alone, so every rank
    /// finds the same split.
    pub fn by_pairs(offsets: &[usize], n: usize, chunk: usize, ranks: usize) -> ChunkSplit {
        let chunk = chunk.max(1);
        let nchunks = n.div_ceil(chunk);
        let total = offsets.get(n).copied().unwrap_or(0);
        let before = |c: usize| -> usize {
            if total == 0 {
                c // no pairs: balance the particles
            } else {
                offsets[(c * chunk).min(n)]
            }
        };
        let whole = if total == 0 { nchunks } else { total };
        let mut starts = Vec::with_capacity(ranks + 1);
        let mut c = 0;
        for r in 0..ranks {
            let target = (whole as u128 * r as u128 / ranks as u128) as usize;
            while c < nchunks && before(c) < target {
                c += 1;
            }
            starts.push(c);
        }
        starts.push(nchunks);
        ChunkSplit {
            chunks: starts.windows(2).map(|w| w[0]..w[1]).collect(),
            chunk,
            n,
        }
    }

    /// The particles of rank r's chunks.
    pub fn particles(&self, r: usize) -> Range<usize> {
        let c = &self.chunks[r];
        (c.start * self.chunk).min(self.n)..(c.end * self.chunk).min(self.n)
    }

    /// Rank r's part of an array indexed by a CSR offset per particle (`first(i)` the first
    /// element of particle i), `width` values per element.
    pub fn elements(&self, r: usize, first: impl Fn(usize) -> usize, width: usize) -> Range<usize> {
        let p = self.particles(r);
        first(p.start) * width..first(p.end) * width
    }

    /// `per_rank(r)` for every rank, in rank order.
    pub fn each<T>(&self, per_rank: impl Fn(usize) -> T) -> Vec<T> {
        (0..self.chunks.len()).map(per_rank).collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Chunks of 2 particles, pairs per chunk 4, 0, 2, 2: on 2 ranks 4 pairs each.
    #[test]
    fn balances_pairs_over_contiguous_chunks() {
        let offsets = [0, 4, 4, 4, 4, 5, 6, 7, 8];
        let s = ChunkSplit::by_pairs(&offsets, 8, 2, 2);
        assert_eq!(s.chunks, vec![0..1, 1..4]);
        assert_eq!(s.particles(1), 2..8);
        assert_eq!(s.elements(1, |i| offsets[i], 3), 12..24);
        let s = ChunkSplit::by_pairs(&offsets, 8, 2, 3);
        assert_eq!(s.chunks, vec![0..1, 1..3, 3..4]);
        // more ranks than chunks: some get none, the ranges still tile the chunks
        let s = ChunkSplit::by_pairs(&offsets, 8, 2, 6);
        assert_eq!(s.chunks, vec![0..1, 1..1, 1..1, 1..3, 3..3, 3..4]);
    }

    #[test]
    fn without_pairs_balances_chunks() {
        let offsets = [0; 7];
        let s = ChunkSplit::by_pairs(&offsets, 6, 1, 3);
        assert_eq!(s.chunks, vec![0..2, 2..4, 4..6]);
        assert_eq!(ChunkSplit::by_pairs(&[0], 0, 4, 2).chunks, vec![0..0, 0..0]);
    }
}
