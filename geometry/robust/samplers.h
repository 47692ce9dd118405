// Samplers of the robust loop: uniform, and PROSAC's progressive sampling (Chum & Matas 2005)
// when the data carry a confidence. Both draw from one seeded generator, so the same seed
// gives the same samples.
#pragma once

#include <cmath>
#include <random>
#include <vector>

namespace twoview {

// `count` distinct integers in [0, range).
inline void DrawDistinct(std::mt19937_64& rng, int range, int count, int* out) {
  std::uniform_int_distribution<int> pick(0, range - 1);
  for (int k = 0; k < count; ++k) {
    int v;
    bool dup;
    do {
      v = pick(rng);
      dup = false;
      for (int j = 0; j < k; ++j) dup |= (out[j] == v);
    } while (dup);
    out[k] = v;
  }
}

class UniformSampler {
 public:
  UniformSampler(int num_data, int sample_size) : n_(num_data), m_(sample_size) {}
  void Sample(std::mt19937_64& rng, int* out) { DrawDistinct(rng, n_, m_, out); }

 private:
  int n_, m_;
};

// Draws from the `n` most confident data (positions in confidence order), n growing with the
// iteration count until it reaches all data. The caller maps positions to data indices.
class ProsacSampler {
 public:
  ProsacSampler(int num_data, int sample_size, int max_samples)
      : N_(num_data), m_(sample_size), n_(sample_size) {
    Tn_ = max_samples;
    for (int i = 0; i < m_; ++i) Tn_ *= double(n_ - i) / double(N_ - i);
  }
  void Sample(std::mt19937_64& rng, int* out) {
    ++t_;
    if (t_ >= Tn_prime_ && n_ < N_) {
      const double Tn1 = Tn_ * (n_ + 1.0) / (n_ + 1.0 - m_);
      Tn_prime_ += static_cast<long>(std::ceil(Tn1 - Tn_));
      Tn_ = Tn1;
      ++n_;
    }
    int num_random = m_, range = n_;
    if (Tn_prime_ >= t_ && n_ > m_) {
      // Standard PROSAC: the newest datum n-1 plus m-1 from the n-1 before it.
      out[m_ - 1] = n_ - 1;
      num_random = m_ - 1;
      range = n_ - 1;
    }
    DrawDistinct(rng, range, num_random, out);
  }
  // Size of the current sampling set (the most confident n).
  int n() const { return n_; }

 private:
  int N_, m_, n_;
  double Tn_;
  long t_ = 0, Tn_prime_ = 1;
};

}  // namespace twoview
