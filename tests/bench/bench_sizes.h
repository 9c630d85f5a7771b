#pragma once
// The frame sizes every benchmark runs at: the paper's 500×312 and 2× and 4× its pixel count (sides × 1, √2, 2;
// SyntheticSceneGenerator scales f, cx, cy with the frame), so that each reports a log-log slope in pixels.

#include <array>

namespace facade::bench {

struct FrameSize
{
  int width;
  int height;
  const char* name;
};

constexpr std::array<FrameSize, 3> kSizes{{{500, 312, "500x312"}, {707, 441, "707x441"}, {1000, 624, "1000x624"}}};

}  // namespace facade::bench
