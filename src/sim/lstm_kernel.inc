// The LSTM actuator's float32 kernel, included by actuator.cpp once per vector width: GECCO_LSTM_NS
// names the namespace, GECCO_LSTM_WIDTH is the floats per vector (4: SSE2, which every x86-64 CPU
// has, or GCC's generic vectors elsewhere; 8: AVX2 and 16: AVX-512F, compiled under #pragma GCC
// target and chosen at run time). No FMA in any (target avx2 does not enable it, the AVX-512F one is
// compiled with contraction off, the default build has none): every lane does exactly the float
// operations, in the same order, a scalar loop would, so every width gives the same bits (tests/sim
// checks it on every machine it runs on).
//
// Written with explicit vectors rather than left to the auto-vectoriser, which gives up on the
// clamps. Layout (structure of arrays): every buffer is row-major, one row per network quantity,
// one float per joint along the row, so every gate product is one weight times a row of joints.
namespace GECCO_LSTM_NS {

constexpr int kPack = GECCO_LSTM_WIDTH;
typedef float FV __attribute__((vector_size(4 * GECCO_LSTM_WIDTH)));
typedef std::uint32_t UV __attribute__((vector_size(4 * GECCO_LSTM_WIDTH)));

inline FV load(const float* p) {
  FV v;
  std::memcpy(&v, p, sizeof v);
  return v;
}
inline void store(float* p, FV v) { std::memcpy(p, &v, sizeof v); }
// Every lane x, exactly (FV{} + x would turn -0 into +0 and cost an add).
inline FV splat(float x) {
#if GECCO_LSTM_WIDTH == 16
  return _mm512_set1_ps(x);
#elif GECCO_LSTM_WIDTH == 8
  return _mm256_set1_ps(x);
#elif defined(__SSE__)
  return _mm_set1_ps(x);
#else
  FV v;
  for (int i = 0; i < kPack; ++i) v[i] = x;
  return v;
#endif
}
// a < b ? a : b and a > b ? a : b, lane by lane: what minps/maxps compute, but GCC turns the vector
// ternary into four compare-and-blend instructions.
inline FV vmin(FV a, FV b) {
#if GECCO_LSTM_WIDTH == 16
  return _mm512_maskz_min_ps(0xffff, a, b);  // _mm512_min_ps trips GCC 12's uninitialised warning
#elif GECCO_LSTM_WIDTH == 8
  return _mm256_min_ps(a, b);
#elif defined(__SSE__)
  return _mm_min_ps(a, b);
#else
  return a < b ? a : b;
#endif
}
inline FV vmax(FV a, FV b) {
#if GECCO_LSTM_WIDTH == 16
  return _mm512_maskz_max_ps(0xffff, a, b);
#elif GECCO_LSTM_WIDTH == 8
  return _mm256_max_ps(a, b);
#elif defined(__SSE__)
  return _mm_max_ps(a, b);
#else
  return a > b ? a : b;
#endif
}

/// 2^z for |z| <= 63, z clamped there (beyond, a gate is 0 or 1 to 1e-19; the clamp keeps 2^n and
/// the product of two 1 + 2^z finite). 2^z = 2^n 2^f with n = round(z), |f| <= 1/2: n goes straight
/// into the exponent bits and 2^f is a degree-6 Chebyshev fit (relative error 2e-9, below float's
/// 6e-8). std::exp has no vector form without -ffast-math.
inline FV exp2Clamped(FV z) {
  z = vmax(vmin(z, splat(63.0f)), splat(-63.0f));
  const FV round = splat(12582912.0f);  // 1.5 * 2^23: z + round rounds z to an integer
  const FV t = z + round;
  const FV f = z - (t - round);
  FV p = splat(1.54614449e-4f);
  p = p * f + 1.34004280e-3f;
  p = p * f + 9.61805694e-3f;
  p = p * f + 5.55032715e-2f;
  p = p * f + 2.40226507e-1f;
  p = p * f + 6.93147182e-1f;
  p = p * f + 1.0f;
  UV tb, pb;
  std::memcpy(&tb, &t, sizeof tb);
  std::memcpy(&pb, &p, sizeof pb);
  // The low 9 bits of t's pattern are n (two's complement): shifted up they add n to p's exponent.
  pb += tb << 23;
  std::memcpy(&p, &pb, sizeof p);
  return p;
}

/// gates = [W R] [x; h] + b for NP vectors of joints (one row of `gates` per gate, `stride` floats
/// apart). A weight is broadcast from memory (one load on AVX2 and AVX-512); the weights stay small
/// enough to be shared by every World's actuator and stay in cache.
template <int NP>
void gateProducts(const float* wr, const float* b, int rows, int cols, const float* xh, int stride, float* gates) {
  for (int g = 0; g < rows; ++g) {
    FV acc[NP];
    for (int p = 0; p < NP; ++p) acc[p] = splat(b[g]);
    const float* w = wr + static_cast<std::ptrdiff_t>(g) * cols;
#pragma GCC unroll 16
    for (int k = 0; k < cols; ++k) {
      const FV wk = splat(w[k]);
      const float* x = xh + static_cast<std::ptrdiff_t>(k) * stride;
      for (int p = 0; p < NP; ++p) acc[p] += wk * load(x + kPack * p);
    }
    float* out = gates + static_cast<std::ptrdiff_t>(g) * stride;
    for (int p = 0; p < NP; ++p) store(out + kPack * p, acc[p]);
  }
}

/// c = f c + i g, h = o tanh(c) for NP vectors of joints; gate rows in ONNX's order (i, o, f, c).
/// The gates arrive pre-multiplied (the weights carry the factor) so that with p = 2^z,
/// sigmoid(a) = 1 / (1 + p) for z = -a log2 e and tanh(a) = (1 - p) / (1 + p) for z = -2 a log2 e;
/// products of them share one division. Over every finite float, against sigmoid and tanh in double
/// precision, the error is at most 9.5e-8 and 1.3e-7 (float's own 1 / (1 + std::exp(-a)) and
/// std::tanh: 8.9e-8 and 1.0e-7); tests/sim bounds the torque against a double-precision network.
/// First 2^z of every gate row, then the cell: many independent long dependency chains
/// (polynomial, division) in short loop bodies, which the CPU overlaps.
template <int NP>
void cellUpdate(float* gates, int hidden, int stride, float* c, float* h) {
  for (int r = 0; r < 4 * hidden; ++r) {
    float* g = gates + static_cast<std::ptrdiff_t>(r) * stride;
    for (int p = 0; p < NP; ++p) store(g + kPack * p, exp2Clamped(load(g + kPack * p)));
  }
  const FV tanh_scale = splat(-2.0f * kLog2e);
  for (int k = 0; k < hidden; ++k) {
    const float* gi = gates + static_cast<std::ptrdiff_t>(k) * stride;
    const float* go = gi + static_cast<std::ptrdiff_t>(hidden) * stride;
    const float* gf = go + static_cast<std::ptrdiff_t>(hidden) * stride;
    const float* gc = gf + static_cast<std::ptrdiff_t>(hidden) * stride;
    float* ck = c + static_cast<std::ptrdiff_t>(k) * stride;
    float* hk = h + static_cast<std::ptrdiff_t>(k) * stride;
    for (int p = 0; p < NP; ++p) {
      const int o = kPack * p;
      const FV pg = load(gc + o);
      // f c + i g = c / (1 + p_f) + (1 - p_g) / ((1 + p_i) (1 + p_g))
      const FV cn = load(ck + o) / (1.0f + load(gf + o)) + (1.0f - pg) / ((1.0f + load(gi + o)) * (1.0f + pg));
      store(ck + o, cn);
      const FV pc = exp2Clamped(tanh_scale * cn);
      store(hk + o, (1.0f - pc) / ((1.0f + load(go + o)) * (1.0f + pc)));  // o tanh(c)
    }
  }
}

/// Every layer and the Linear head for the NP vectors of joints from lane `off`.
template <int NP, typename Layer>
void runBlock(const KernelArgs<Layer>& a, int off) {
  const int H = a.hidden, P = a.lanes;
  for (int l = 0; l < a.num_layers; ++l) {
    const Layer& L = a.layers[l];
    gateProducts<NP>(L.wr.data(), L.b.data(), 4 * H, L.cols, a.xh + static_cast<std::size_t>(L.row0) * P + off, P,
                     a.gates + off);
    cellUpdate<NP>(a.gates + off, H, P, a.c + static_cast<std::size_t>(l) * H * P + off,
                   a.xh + static_cast<std::size_t>(L.row0 + L.cols - H) * P + off);
  }
  const float* h = a.xh + static_cast<std::size_t>(a.layers[a.num_layers - 1].row0 + a.layers[a.num_layers - 1].cols - H) * P + off;
  FV acc[NP] = {};
  for (int k = 0; k < H; ++k)
    for (int p = 0; p < NP; ++p) acc[p] += splat(a.head_w[k]) * load(h + static_cast<std::size_t>(k) * P + kPack * p);
  for (int p = 0; p < NP; ++p) store(a.out + off + kPack * p, acc[p]);
}

/// The whole network for every joint, in blocks of up to four vectors (the accumulators of one gate
/// row then stay in registers). a.lanes is a multiple of kPack.
template <typename Layer>
void run(const KernelArgs<Layer>& a) {
  for (int off = 0; off < a.lanes; off += 4 * kPack) {
    switch (std::min(4 * kPack, a.lanes - off) / kPack) {
      case 1: runBlock<1>(a, off); break;
      case 2: runBlock<2>(a, off); break;
      case 3: runBlock<3>(a, off); break;
      default: runBlock<4>(a, off); break;
    }
  }
}

}  // namespace GECCO_LSTM_NS
