#include "macsi/perception/appearance/mid_features.h"

#include <algorithm>
#include <cmath>
#include <initializer_list>

namespace macsi::appearance {

namespace {

constexpr double kTwoPi = 6.283185307179586;

uint64_t SplitMix(uint64_t x) {
  x += 0x9e3779b97f4a7c15ull;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ull;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebull;
  return x ^ (x >> 31);
}

uint64_t Key(std::initializer_list<uint64_t> parts) {
  uint64_t h = 0x51ed270b27a1f3d5ull;
  for (uint64_t p : parts) h = SplitMix(h ^ p);
  return h;
}

// Bin of an angle (radians, any range) among n equal sectors.
int AngleBin(double a, int n) {
  a = std::fmod(a, kTwoPi);
  if (a < 0) a += kTwoPi;
  return std::min(n - 1, static_cast<int>(a * n / kTwoPi));
}

int DistanceBin(double ratio, int n) {
  const double l = std::log2(std::max(ratio, 1e-6)) + 1.0;
  return std::clamp(static_cast<int>(std::floor(l)), 0, n - 1);
}

}  // namespace

std::vector<MidFeature> ComputeMidFeatures(const LowLevelFeatures& f, const FeatureWords& words,
                                           const MidFeatureConfig& cfg) {
  std::vector<MidFeature> out;
  const int nk = static_cast<int>(f.keypoints.size());
  const int ns = static_cast<int>(f.superpixels.size());
  auto emit = [&](MidFeatureKind kind, uint64_t key, int32_t a, int32_t b, int32_t c) {
    out.push_back({key, 1.f, kind, {a, b, c}});
  };

  // keypoint pairs and triples over each keypoint's nearest neighbours
  std::vector<std::pair<float, int>> near;
  for (int i = 0; i < nk && static_cast<int>(words.keypoint.size()) == nk; ++i) {
    const Keypoint& ki = f.keypoints[i];
    if (words.keypoint[i].empty()) continue;
    near.clear();
    const float max_d = static_cast<float>(cfg.max_pair_distance_scale * ki.scale);
    for (int j = 0; j < nk; ++j) {
      if (j == i || words.keypoint[j].empty()) continue;
      const float d = std::hypot(f.keypoints[j].cx - ki.cx, f.keypoints[j].cy - ki.cy);
      if (d <= max_d) near.push_back({d, j});
    }
    const int k = std::min<int>(cfg.keypoint_neighbours, static_cast<int>(near.size()));
    std::partial_sort(near.begin(), near.begin() + k, near.end());

    std::vector<int> dir_bin(k);
    std::vector<double> dir(k);
    for (int n = 0; n < k; ++n) {
      const Keypoint& kj = f.keypoints[near[n].second];
      const double dx = kj.cx - ki.cx, dy = kj.cy - ki.cy;
      // coincident keypoints (one location, several orientations) get their own direction bin
      const bool coincident = near[n].first < 0.5f;
      dir[n] = coincident ? 0.0 : std::atan2(dy, dx) - ki.angle;
      dir_bin[n] = coincident ? cfg.angle_bins : AngleBin(dir[n], cfg.angle_bins);
      const int orient = AngleBin(kj.angle - ki.angle, cfg.orientation_bins);
      const int dist = DistanceBin(near[n].first / std::max(ki.scale, 1e-3f), cfg.distance_bins);
      for (uint32_t wi : words.keypoint[i])
        for (uint32_t wj : words.keypoint[near[n].second])
          emit(MidFeatureKind::kKeypointPair,
               Key({1, wi, wj, static_cast<uint64_t>(dir_bin[n]), static_cast<uint64_t>(orient),
                    static_cast<uint64_t>(dist)}),
               i, near[n].second, -1);
    }
    const int kt = std::min(k, cfg.triple_neighbours);
    for (int a = 0; a < kt; ++a) {
      for (int b = a + 1; b < kt; ++b) {
        // order the two neighbours by direction so the key does not depend on distance order
        double da = std::fmod(dir[a], kTwoPi), db = std::fmod(dir[b], kTwoPi);
        if (da < 0) da += kTwoPi;
        if (db < 0) db += kTwoPi;
        const int first = da <= db ? a : b, second = da <= db ? b : a;
        const int ja = near[first].second, jb = near[second].second;
        for (uint32_t wi : words.keypoint[i])
          for (uint32_t wa : words.keypoint[ja])
            for (uint32_t wb : words.keypoint[jb])
              emit(MidFeatureKind::kKeypointTriple,
                   Key({2, wi, wa, wb, static_cast<uint64_t>(dir_bin[first]),
                        static_cast<uint64_t>(dir_bin[second])}),
                   i, ja, jb);
      }
    }
  }

  // colour pairs and triangles over the superpixel adjacency graph (directions in image axes)
  if (static_cast<int>(words.superpixel.size()) == ns) {
    auto direction = [&](int s, int t) {
      return std::atan2(f.superpixels[t].cy - f.superpixels[s].cy, f.superpixels[t].cx - f.superpixels[s].cx);
    };
    for (int s = 0; s < ns; ++s) {
      const std::vector<int32_t>& nb = f.superpixels[s].neighbours;
      if (words.superpixel[s].empty()) continue;
      if (cfg.colour_pairs) {
        for (int32_t t : nb) {
          if (words.superpixel[t].empty()) continue;
          const int bin = AngleBin(direction(s, t), cfg.colour_direction_bins);
          for (uint32_t cs : words.superpixel[s])
            for (uint32_t ct : words.superpixel[t])
              emit(MidFeatureKind::kColourPair, Key({3, cs, ct, static_cast<uint64_t>(bin)}), nk + s,
                   nk + t, -1);
        }
      }
      if (cfg.colour_triples) {
        for (size_t a = 0; a < nb.size(); ++a) {
          for (size_t b = a + 1; b < nb.size(); ++b) {
            const int32_t t = nb[a], u = nb[b];
            if (words.superpixel[t].empty() || words.superpixel[u].empty()) continue;
            const std::vector<int32_t>& nt = f.superpixels[t].neighbours;
            if (!std::binary_search(nt.begin(), nt.end(), u)) continue;
            double at = direction(s, t), au = direction(s, u);
            const bool t_first = at <= au;
            const int32_t p = t_first ? t : u, q = t_first ? u : t;
            const int bp = AngleBin(t_first ? at : au, cfg.colour_direction_bins);
            const int bq = AngleBin(t_first ? au : at, cfg.colour_direction_bins);
            for (uint32_t cs : words.superpixel[s])
              for (uint32_t cp : words.superpixel[p])
                for (uint32_t cq : words.superpixel[q])
                  emit(MidFeatureKind::kColourTriple,
                       Key({4, cs, cp, cq, static_cast<uint64_t>(bp), static_cast<uint64_t>(bq)}),
                       nk + s, nk + p, nk + q);
          }
        }
      }
    }
    if (cfg.keypoint_colour_pairs && static_cast<int>(words.keypoint.size()) == nk) {
      for (int i = 0; i < nk; ++i) {
        const int32_t s = i < static_cast<int>(f.keypoint_superpixel.size()) ? f.keypoint_superpixel[i] : -1;
        if (s < 0) continue;
        for (uint32_t wi : words.keypoint[i])
          for (uint32_t cs : words.superpixel[s])
            emit(MidFeatureKind::kKeypointColour, Key({5, wi, cs}), i, nk + s, -1);
      }
    }
  }
  return out;
}

}  // namespace macsi::appearance
