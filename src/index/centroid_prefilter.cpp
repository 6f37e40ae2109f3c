#include "index/centroid_prefilter.h"

#include <algorithm>
#include <utility>

#ifdef TOPOMATCH_HAVE_FLANN
#include <flann/flann.hpp>
#endif

namespace topomatch {

#ifdef TOPOMATCH_HAVE_FLANN
struct CentroidPrefilter::Flann {
  uint32_t dims = 0;
  // FLANN keeps pointers to the point rows it is given, so every batch stays alive here.
  std::vector<std::unique_ptr<float[]>> batches;
  std::unique_ptr<flann::Index<flann::L2<float>>> index;
  size_t points = 0, removed = 0;
  size_t bytes = 0;
};
#else
struct CentroidPrefilter::Flann {};
#endif

CentroidPrefilter::CentroidPrefilter(const CentroidBound& bound, bool use_flann) : bound_(bound) {
#ifdef TOPOMATCH_HAVE_FLANN
  if (use_flann && bound.dims() > 0) {
    flann_ = std::make_unique<Flann>();
    flann_->dims = bound.dims();
  }
#else
  (void)use_flann;
#endif
}

CentroidPrefilter::~CentroidPrefilter() = default;

bool CentroidPrefilter::flann_available() {
#ifdef TOPOMATCH_HAVE_FLANN
  return true;
#else
  return false;
#endif
}

bool CentroidPrefilter::uses_flann() const {
  return flann_ != nullptr;
}

void CentroidPrefilter::rebuild(const uint16_t* codes, const uint8_t* live, size_t count) {
#ifdef TOPOMATCH_HAVE_FLANN
  if (!flann_) return;
  Flann& f = *flann_;
  f.batches.clear();
  f.index.reset();
  f.points = f.removed = f.bytes = 0;
  if (count == 0) return;
  const uint32_t d = f.dims;
  std::unique_ptr<float[]> rows(new float[count * d]);
  for (size_t i = 0; i < count; ++i) bound_.scaled(codes + i * d, rows.get() + i * d);
  flann::Matrix<float> m(rows.get(), count, d);
  f.index = std::make_unique<flann::Index<flann::L2<float>>>(m, flann::KDTreeSingleIndexParams(16));
  f.index->buildIndex();
  f.batches.push_back(std::move(rows));
  f.points = count;
  f.bytes = count * d * sizeof(float);
  for (size_t i = 0; i < count; ++i)
    if (!live[i]) remove(static_cast<uint32_t>(i));
#else
  (void)codes, (void)live, (void)count;
#endif
}

void CentroidPrefilter::add(uint32_t slot, const uint16_t* code) {
#ifdef TOPOMATCH_HAVE_FLANN
  if (!flann_) return;
  Flann& f = *flann_;
  (void)slot;  // FLANN numbers points in the order they are added, which is the slot order
  std::unique_ptr<float[]> row(new float[f.dims]);
  bound_.scaled(code, row.get());
  flann::Matrix<float> m(row.get(), 1, f.dims);
  if (!f.index) {
    f.index = std::make_unique<flann::Index<flann::L2<float>>>(m, flann::KDTreeSingleIndexParams(16));
    f.index->buildIndex();
  } else {
    f.index->addPoints(m, 2.0f);
  }
  f.batches.push_back(std::move(row));
  ++f.points;
  f.bytes += f.dims * sizeof(float) + sizeof(std::unique_ptr<float[]>) + 16;
#else
  (void)slot, (void)code;
#endif
}

void CentroidPrefilter::remove(uint32_t slot) {
#ifdef TOPOMATCH_HAVE_FLANN
  if (!flann_ || !flann_->index) return;
  flann_->index->removePoint(slot);
  ++flann_->removed;
#else
  (void)slot;
#endif
}

std::vector<uint32_t> CentroidPrefilter::nearest(const uint16_t* q, size_t k, const uint16_t* codes,
                                                 const uint8_t* live, size_t count) const {
  std::vector<uint32_t> out;
  if (k == 0 || count == 0) return out;
  const uint32_t d = bound_.dims();
#ifdef TOPOMATCH_HAVE_FLANN
  if (flann_ && flann_->index && flann_->points > flann_->removed) {
    std::vector<float> query(d);
    bound_.scaled(q, query.data());
    const size_t want = std::min(k, flann_->points - flann_->removed);
    std::vector<size_t> idx(want);
    std::vector<float> dist(want);
    flann::Matrix<float> qm(query.data(), 1, d);
    flann::Matrix<size_t> im(idx.data(), 1, want);
    flann::Matrix<float> dm(dist.data(), 1, want);
    flann::SearchParams params;
    params.checks = flann::FLANN_CHECKS_UNLIMITED;
    params.cores = 1;
    flann_->index->knnSearch(qm, im, dm, want, params);
    for (size_t i : idx)
      if (i < count && live[i]) out.push_back(static_cast<uint32_t>(i));
    return out;
  }
#endif
  std::vector<std::pair<double, uint32_t>> best;
  best.reserve(std::min(count, k) + 1);
  auto worse = [](const std::pair<double, uint32_t>& a, const std::pair<double, uint32_t>& b) { return a < b; };
  for (size_t s = 0; s < count; ++s) {
    if (!live[s]) continue;
    const double lb = bound_.lower_bound(q, codes + s * d);
    if (best.size() < k) {
      best.push_back({lb, static_cast<uint32_t>(s)});
      std::push_heap(best.begin(), best.end(), worse);
    } else if (lb < best.front().first) {
      std::pop_heap(best.begin(), best.end(), worse);
      best.back() = {lb, static_cast<uint32_t>(s)};
      std::push_heap(best.begin(), best.end(), worse);
    }
  }
  std::sort(best.begin(), best.end());
  for (const auto& b : best) out.push_back(b.second);
  return out;
}

size_t CentroidPrefilter::memory_bytes() const {
#ifdef TOPOMATCH_HAVE_FLANN
  if (flann_ && flann_->index) return flann_->bytes + flann_->index->usedMemory();
#endif
  return 0;
}

}  // namespace topomatch
