#include "msdm_validation/grain_frame.hpp"

#include <stdexcept>

namespace msdm::validation {

GrainFrameAverage::GrainFrameAverage(int nx, int ny)
    : nx_(nx), ny_(ny), sum_(std::size_t(nx) * std::size_t(ny), 0.0),
      count_(std::size_t(nx) * std::size_t(ny), 0) {}

void GrainFrameAverage::add(const std::vector<double>& field, int k) {
  if (field.size() != sum_.size())
    throw std::logic_error("GrainFrameAverage: a sample of another block's size");
  // The point i columns along at this sample was at i - k when the load was at its reference.
  for (int j = 0; j < ny_; ++j)
    for (int i = 0; i < nx_; ++i) {
      const int to = i - k;
      if (to < 0 || to >= nx_)
        continue;
      const std::size_t row = std::size_t(j) * std::size_t(nx_);
      sum_[row + std::size_t(to)] += field[row + std::size_t(i)];
      ++count_[row + std::size_t(to)];
    }
  ++samples_;
}

std::vector<double> GrainFrameAverage::mean() const {
  std::vector<double> m(sum_.size(), 0.0);
  for (std::size_t s = 0; s < m.size(); ++s)
    if (count_[s] > 0)
      m[s] = sum_[s] / double(count_[s]);
  return m;
}

} // namespace msdm::validation
