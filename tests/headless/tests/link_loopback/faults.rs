//! The fault-injecting pipe of the loopback proxy: seeded drops, duplicates, delays (so
//! reordering), corruption, truncation, padding and random datagrams, per direction.

/// SplitMix64: a small seeded generator for the faults.
struct Rng(u64);

impl Rng {
    fn next(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }
    fn chance(&mut self, p: f64) -> bool {
        ((self.next() >> 11) as f64 / (1u64 << 53) as f64) < p
    }
    fn below(&mut self, n: usize) -> usize {
        (self.next() % n.max(1) as u64) as usize
    }
}

/// Fault probabilities of one direction of the proxy.
#[derive(Clone, Copy, Default)]
pub struct Faults {
    drop: f64,
    dup: f64,
    delay: f64,
    max_delay: f64,
    corrupt: f64,
    truncate: f64,
    pad: f64,
    garbage: f64,
}

pub const HARSH: Faults = Faults {
    drop: 0.30,
    dup: 0.10,
    delay: 0.20,
    max_delay: 0.200,
    corrupt: 0.05,
    truncate: 0.05,
    pad: 0.03,
    garbage: 0.03,
};

/// One direction of the proxy: faults, then a queue released by (simulated) time.
pub struct Pipe {
    pub faults: Faults,
    pub outage: bool,
    rng: Rng,
    pub queue: Vec<(f64, u64, Vec<u8>)>,
    pub order: u64,
    pub injected: [u64; 7],
}

impl Pipe {
    pub fn new(seed: u64) -> Self {
        Self {
            faults: Faults::default(),
            outage: false,
            rng: Rng(seed),
            queue: Vec::new(),
            order: 0,
            injected: [0; 7],
        }
    }

    pub fn push(&mut self, bytes: &[u8], t: f64) {
        let f = self.faults;
        if self.outage || self.rng.chance(f.drop) {
            self.injected[0] += 1;
            return;
        }
        let copies = if self.rng.chance(f.dup) { 2 } else { 1 };
        self.injected[1] += copies - 1;
        for _ in 0..copies {
            let mut b = bytes.to_vec();
            if self.rng.chance(f.corrupt) {
                // One byte changed: a burst of ≤ 8 bits, always caught by CRC-16 or tag.
                let i = self.rng.below(b.len());
                b[i] ^= 1 + self.rng.below(255) as u8;
                self.injected[2] += 1;
            }
            if self.rng.chance(f.truncate) {
                b.truncate(self.rng.below(b.len()));
                self.injected[3] += 1;
            }
            if self.rng.chance(f.pad) {
                b.extend((0..1 + self.rng.below(8)).map(|_| self.rng.next() as u8));
                self.injected[4] += 1;
            }
            let mut at = t;
            if self.rng.chance(f.delay) {
                at += f.max_delay * self.rng.below(1001) as f64 / 1000.0;
                self.injected[5] += 1;
            }
            self.order += 1;
            self.queue.push((at, self.order, b));
        }
        if self.rng.chance(f.garbage) {
            let n = self.rng.below(40);
            let g = (0..n).map(|_| self.rng.next() as u8).collect();
            self.order += 1;
            self.queue.push((t, self.order, g));
            self.injected[6] += 1;
        }
    }

    /// Everything due by `t`, in release order.
    pub fn due(&mut self, t: f64) -> Vec<Vec<u8>> {
        let (mut out, keep): (Vec<_>, Vec<_>) = self.queue.drain(..).partition(|q| q.0 <= t);
        self.queue = keep;
        out.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)));
        out.into_iter().map(|q| q.2).collect()
    }
}
