//! The fixed-size traversal stack and cache-line prefetches.

use super::node::{BvhNode, WIDTH};
use std::mem::MaybeUninit;

/// Traversal stack entries: the binary depth cap (60) collapses to at most
/// 60 / log2(WIDTH) levels, each leaving at most WIDTH − 1 pending siblings,
/// plus room for the fixed-size push of WIDTH.
pub(crate) const STACK: usize = (WIDTH - 1) * (60 / WIDTH.trailing_zeros() as usize) + 2 * WIDTH;

/// Asks for the cache lines of `bytes` bytes at `p`.
#[inline(always)]
pub(crate) fn prefetch_bytes<T>(p: *const T, bytes: usize) {
    #[cfg(target_arch = "x86_64")]
    {
        use std::arch::x86_64::{_MM_HINT_T0, _mm_prefetch};
        let p = p.cast::<i8>();
        // SAFETY: a prefetch never faults, whatever the address.
        #[allow(unsafe_code)]
        unsafe {
            for line in (0..bytes).step_by(64) {
                _mm_prefetch::<_MM_HINT_T0>(p.wrapping_add(line));
            }
        }
    }
    #[cfg(not(target_arch = "x86_64"))]
    let _ = (p, bytes);
}

/// Asks for a node's cache lines ahead of its test.
#[inline(always)]
pub(super) fn prefetch(n: &BvhNode) {
    prefetch_bytes(n, std::mem::size_of::<BvhNode>());
}

/// A traversal stack. Not zeroed when made: a zeroed one would cost every
/// ray a memset of its whole size (about 2 KiB for closest-hit entries).
pub(super) struct Stack<T> {
    items: [MaybeUninit<T>; STACK],
    len: usize,
}

impl<T: Copy> Stack<T> {
    #[inline(always)]
    pub(super) fn new() -> Self {
        Self { items: [const { MaybeUninit::uninit() }; STACK], len: 0 }
    }

    /// Pushes the first `n` entries of `block`. The whole block is written (a
    /// fixed-size copy, no memcpy call), so the entry after the last pushed
    /// one may be read by the caller from `block` instead.
    #[inline(always)]
    pub(super) fn push(&mut self, block: &[T; WIDTH], n: usize) {
        let top: &mut [MaybeUninit<T>; WIDTH] =
            (&mut self.items[self.len..self.len + WIDTH]).try_into().expect("stack has room");
        *top = block.map(MaybeUninit::new);
        self.len += n;
    }

    /// Pushes one entry.
    #[inline(always)]
    pub(super) fn push1(&mut self, item: T) {
        self.items[self.len] = MaybeUninit::new(item);
        self.len += 1;
    }

    #[inline(always)]
    pub(super) fn pop(&mut self) -> Option<T> {
        self.len = self.len.checked_sub(1)?;
        // SAFETY: `push` wrote every position below `len`, and `len` only
        // grows by `push`.
        #[allow(unsafe_code)]
        Some(unsafe { self.items[self.len].assume_init() })
    }
}
