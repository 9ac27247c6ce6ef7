// Google Benchmark of the simulated RGB-D sensor's parts: the depth noise model alone and whole
// frames (render, read-back, metric depth, optional noise) at the two resolutions of
// `macsi bench sim`. Process CPU time is reported beside wall time: llvmpipe rasterises on its
// own threads.
#include <benchmark/benchmark.h>

#include "macsi/sim/catalogue.h"
#include "macsi/sim/depth_noise.h"
#include "macsi/sim/scene.h"
#include "macsi/sim/world.h"

namespace macsi::sim {
namespace {

std::unique_ptr<World> TableWorld(int width, int height) {
  static const ObjectCatalogue* catalogue = new ObjectCatalogue(LoadDefaultCatalogue());
  SceneSpec scene = MakeTableScene(ExperimentIIIBObjects(), *catalogue, 1, true);
  scene.camera.width = width;
  scene.camera.height = height;
  return World::Create(scene, *catalogue);
}

void BM_DepthNoise(benchmark::State& state) {
  auto world = TableWorld(static_cast<int>(state.range(0)), static_cast<int>(state.range(1)));
  const RgbdFrame clean = world->Render(kOverheadCamera, false);
  cv::Mat depth;
  uint64_t seed = 1;
  for (auto _ : state) {
    clean.depth.copyTo(depth);
    ApplyDepthNoise(depth, clean.camera.intrinsics.fx, seed++);
    benchmark::DoNotOptimize(depth.data);
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_DepthNoise)->Args({320, 240})->Args({640, 480})->Unit(benchmark::kMillisecond);

void BM_RgbdFrame(benchmark::State& state) {
  auto world = TableWorld(static_cast<int>(state.range(0)), static_cast<int>(state.range(1)));
  const bool noise = state.range(2) != 0;
  world->Render(kOverheadCamera, noise);  // context creation and first upload
  for (auto _ : state) {
    RgbdFrame f = world->Render(kOverheadCamera, noise);
    benchmark::DoNotOptimize(f.depth.data);
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_RgbdFrame)
    ->ArgNames({"w", "h", "noise"})
    ->Args({320, 240, 0})
    ->Args({320, 240, 1})
    ->Args({640, 480, 0})
    ->Args({640, 480, 1})
    ->Unit(benchmark::kMillisecond)
    ->MeasureProcessCPUTime()
    ->UseRealTime();

}  // namespace
}  // namespace macsi::sim

BENCHMARK_MAIN();
