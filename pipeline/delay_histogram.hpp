// The delays of a live run (chunk arrival to its rows on the output), in
// bounded memory: a run of hours adds a sample per tick, so the samples
// are not kept but counted in log-spaced bins, 2 % wide from 1 us to
// 1000 s; a quantile is its bin's geometric centre, within 1 % of the
// sample's value (timing figures: not part of the deterministic summary).
#pragma once

#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>

namespace pltrack {

class DelayHistogram {
 public:
  void add(double seconds) {
    ++bins_[bin(seconds)];
    ++count_;
  }
  std::uint64_t count() const { return count_; }
  // Nearest rank: the smallest bin holding at least ceil(q * count) samples
  // below and in it (q in (0, 1]); 0 without samples.
  double quantile(double q) const {
    if (count_ == 0) return 0;
    const auto rank = static_cast<std::uint64_t>(std::ceil(q * static_cast<double>(count_)));
    std::uint64_t seen = 0;
    for (std::size_t i = 0; i < kBins; ++i) {
      seen += bins_[i];
      if (seen >= rank && seen > 0) return kMin * std::pow(kRatio, static_cast<double>(i) + 0.5);
    }
    return kMin * std::pow(kRatio, static_cast<double>(kBins) - 0.5);
  }

 private:
  static constexpr double kMin = 1e-6;   // s: everything below is in bin 0
  static constexpr double kRatio = 1.02;  // bin width
  static constexpr std::size_t kBins = 1047;  // up to kMin * 1.02^1047 = 1000 s; beyond: the last bin

  static std::size_t bin(double seconds) {
    if (!(seconds > kMin)) return 0;  // also NaN
    const double i = std::floor(std::log(seconds / kMin) / std::log(kRatio));
    return i >= static_cast<double>(kBins - 1) ? kBins - 1 : static_cast<std::size_t>(i);
  }

  std::array<std::uint64_t, kBins> bins_{};
  std::uint64_t count_ = 0;
};

}  // namespace pltrack
