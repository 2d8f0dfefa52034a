//! The transposes of [`super::LaneBlock::gather`] and [`super::LaneBlock::scatter`] for one
//! to eight lanes at a stride of eight, 8 × 8 blocks in vector registers: AVX-512 (a register
//! per row of eight doubles) and AVX2 (two per row: four 4 × 4 transposes). A copy, so the
//! same bits as the scalar loops of lanes.rs, which store one double at a time (64 stores per
//! block of eight rows); for speed only.

/// The instruction set a transpose runs with (lanes.rs maps its SIMD levels onto these; the
/// others have no kernel here).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(super) enum Isa {
    Avx512,
    Avx2,
}

/// Eight rows of eight doubles.
type Block = [[f64; 8]; 8];

/// Copy the `sources` (one to eight, length n each) into `data` (n rows of eight lanes; the
/// lanes past the sources, a block's padding, are set to 0) with the kernel of `isa`; false
/// (nothing done) where this CPU or this build has none for it.
pub(super) fn gather8(isa: Isa, data: &mut [f64], sources: &[&[f64]]) -> bool {
    arch::run(isa, Job::Gather { data, sources })
}

/// Copy the first lanes of `data` (n rows of eight lanes) out into the `targets` (one to
/// eight), as [`gather8`] the other way.
pub(super) fn scatter8(isa: Isa, data: &[f64], targets: &mut [&mut [f64]]) -> bool {
    arch::run(isa, Job::Scatter { data, targets })
}

/// The transpose of an 8 × 8 block, out[k][l] = a[l][k], in code compiled for one level (a
/// trait rather than a closure: written as a closure passed in, the intrinsics were not
/// inlined, each one a call, and the copy ran some 20 times slower than the scalar loops).
trait Kernel: Copy {
    fn block(self, a: &Block) -> Block;
}

enum Job<'a, 'b> {
    Gather { data: &'a mut [f64], sources: &'a [&'b [f64]] },
    Scatter { data: &'a [f64], targets: &'a mut [&'b mut [f64]] },
}

impl Job<'_, '_> {
    /// The job with `k` transposing each block; the rows after the last whole block are
    /// copied one by one.
    #[inline(always)]
    fn run(self, k: impl Kernel) {
        match self {
            Job::Gather { data, sources } => {
                let (rows, _) = data.as_chunks_mut::<8>();
                let n = rows.len();
                let mut blocks = rows.chunks_exact_mut(8);
                for (b, rb) in (&mut blocks).enumerate() {
                    let a: Block = std::array::from_fn(|l| match sources.get(l) {
                        Some(src) => src[8 * b..8 * b + 8].try_into().expect("eight rows"),
                        None => [0.0; 8],
                    });
                    rb.copy_from_slice(&k.block(&a));
                }
                let tail = blocks.into_remainder();
                let done = n - tail.len();
                for (r, row) in tail.iter_mut().enumerate() {
                    *row = std::array::from_fn(|l| sources.get(l).map_or(0.0, |src| src[done + r]));
                }
            }
            Job::Scatter { data, targets } => {
                let (rows, _) = data.as_chunks::<8>();
                let mut blocks = rows.chunks_exact(8);
                for (b, rb) in (&mut blocks).enumerate() {
                    let a: &Block = rb.try_into().expect("eight rows");
                    let t = k.block(a);
                    for (l, target) in targets.iter_mut().enumerate() {
                        target[8 * b..8 * b + 8].copy_from_slice(&t[l]);
                    }
                }
                let tail = blocks.remainder();
                let done = rows.len() - tail.len();
                for (r, row) in tail.iter().enumerate() {
                    for (l, t) in targets.iter_mut().enumerate() {
                        t[done + r] = row[l];
                    }
                }
            }
        }
    }
}

#[cfg(target_arch = "x86_64")]
mod arch {
    use super::{Block, Isa, Job, Kernel};
    use core::arch::x86_64::{__m256d, __m512d};
    use pulp::x86::{V3, V4};

    /// The job with `isa` inside code compiled for it; false where the CPU lacks it.
    pub(super) fn run(isa: Isa, job: Job<'_, '_>) -> bool {
        match isa {
            Isa::Avx512 => match V4::try_new() {
                Some(s) => s.vectorize(
                    #[inline(always)]
                    || job.run(s),
                ),
                None => return false,
            },
            Isa::Avx2 => match V3::try_new() {
                Some(s) => s.vectorize(
                    #[inline(always)]
                    || job.run(s),
                ),
                None => return false,
            },
        }
        true
    }

    /// out[k][l] = a[l][k] with AVX-512: unpack pairs of rows (t), then take 128-bit
    /// quarters twice (shuffle_f64x2: 0x88 takes quarters 0 and 2 of each operand, 0xDD 1
    /// and 3).
    impl Kernel for V4 {
        #[inline(always)]
        fn block(self, a: &Block) -> Block {
            let f = self.avx512f;
            let r = |i: usize| -> __m512d { pulp::cast(a[i]) };
            // t0 = (a00 a10 a02 a12 a04 a14 a06 a16), t1 the odd columns of rows 0, 1; and so on.
            let (t0, t1) = (f._mm512_unpacklo_pd(r(0), r(1)), f._mm512_unpackhi_pd(r(0), r(1)));
            let (t2, t3) = (f._mm512_unpacklo_pd(r(2), r(3)), f._mm512_unpackhi_pd(r(2), r(3)));
            let (t4, t5) = (f._mm512_unpacklo_pd(r(4), r(5)), f._mm512_unpackhi_pd(r(4), r(5)));
            let (t6, t7) = (f._mm512_unpacklo_pd(r(6), r(7)), f._mm512_unpackhi_pd(r(6), r(7)));
            // u0 = columns 0 and 4 of rows 0–3 in pairs, u1 columns 2 and 6, u2 1 and 5, u3 3 and 7;
            // u4..u7 the same of rows 4–7.
            let (u0, u1) = (f._mm512_shuffle_f64x2::<0x88>(t0, t2), f._mm512_shuffle_f64x2::<0xDD>(t0, t2));
            let (u2, u3) = (f._mm512_shuffle_f64x2::<0x88>(t1, t3), f._mm512_shuffle_f64x2::<0xDD>(t1, t3));
            let (u4, u5) = (f._mm512_shuffle_f64x2::<0x88>(t4, t6), f._mm512_shuffle_f64x2::<0xDD>(t4, t6));
            let (u6, u7) = (f._mm512_shuffle_f64x2::<0x88>(t5, t7), f._mm512_shuffle_f64x2::<0xDD>(t5, t7));
            let c = |v: __m512d| -> [f64; 8] { pulp::cast(v) };
            [
                c(f._mm512_shuffle_f64x2::<0x88>(u0, u4)),
                c(f._mm512_shuffle_f64x2::<0x88>(u2, u6)),
                c(f._mm512_shuffle_f64x2::<0x88>(u1, u5)),
                c(f._mm512_shuffle_f64x2::<0x88>(u3, u7)),
                c(f._mm512_shuffle_f64x2::<0xDD>(u0, u4)),
                c(f._mm512_shuffle_f64x2::<0xDD>(u2, u6)),
                c(f._mm512_shuffle_f64x2::<0xDD>(u1, u5)),
                c(f._mm512_shuffle_f64x2::<0xDD>(u3, u7)),
            ]
        }
    }

    /// out[k][l] = a[l][k] with AVX2: four 4 × 4 transposes (unpack pairs, then
    /// permute2f128: 0x20 the low halves of both operands, 0x31 the high ones).
    impl Kernel for V3 {
        #[inline(always)]
        fn block(self, a: &Block) -> Block {
            let f = self.avx;
            let mut out = [[0.0; 8]; 8];
            for (bi, bj) in [(0, 0), (0, 1), (1, 0), (1, 1)] {
                // Rows 4bi.. and columns 4bj.. of `a` become rows 4bj.. and columns 4bi.. of `out`.
                let r: [__m256d; 4] = std::array::from_fn(|i| {
                    let q: [f64; 4] = a[4 * bi + i][4 * bj..4 * bj + 4].try_into().expect("four");
                    pulp::cast(q)
                });
                let (t0, t1) = (f._mm256_unpacklo_pd(r[0], r[1]), f._mm256_unpackhi_pd(r[0], r[1]));
                let (t2, t3) = (f._mm256_unpacklo_pd(r[2], r[3]), f._mm256_unpackhi_pd(r[2], r[3]));
                let o = [
                    f._mm256_permute2f128_pd::<0x20>(t0, t2),
                    f._mm256_permute2f128_pd::<0x20>(t1, t3),
                    f._mm256_permute2f128_pd::<0x31>(t0, t2),
                    f._mm256_permute2f128_pd::<0x31>(t1, t3),
                ];
                for (k, v) in o.into_iter().enumerate() {
                    let q: [f64; 4] = pulp::cast(v);
                    out[4 * bj + k][4 * bi..4 * bi + 4].copy_from_slice(&q);
                }
            }
            out
        }
    }
}

#[cfg(not(target_arch = "x86_64"))]
mod arch {
    use super::{Isa, Job};

    /// No vector kernel off x86-64: the scalar loops of lanes.rs do the job.
    pub(super) fn run(_: Isa, _: Job<'_, '_>) -> bool {
        false
    }
}
