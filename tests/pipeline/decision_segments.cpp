#include <kintraj/pipeline/decision_segments.hpp>

#include <algorithm>
#include <vector>

#include <catch2/catch.hpp>

using namespace kintraj;

TEST_CASE("decision segments merge runs of one label at the window centres", "[pipeline]") {
  auto dec = [](int frame, int label) {
    pipeline::online_decision d;
    d.frame = frame;
    d.first_frame = std::max(0, frame - 59);
    d.label = label;
    return d;
  };
  const std::vector<pipeline::online_decision> ds{dec(69, -1), dec(79, 2), dec(89, 2), dec(99, 2), dec(109, -1), dec(119, 1)};
  const auto s = pipeline::decision_segments(ds, 10);
  REQUIRE(s.size() == 2);
  // Window [20, 79] has centre 50 and labels [45, 54]; the run ends at the centre of [40, 99].
  CHECK(s[0].label == 2);
  CHECK(s[0].first_frame == 45);
  CHECK(s[0].last_frame == 74);
  CHECK(s[1].label == 1);
  CHECK(s[1].first_frame == 85);
  const std::vector<pipeline::labelled_segment> played{{2, 40, 80}, {1, 82, 100}, {0, 200, 220}};
  const auto m = pipeline::match_segments(played, s);
  CHECK(m[0].correct());
  CHECK(m[0].start_error == 5);
  CHECK(m[0].end_error == 6);
  CHECK(m[0].within(6));
  CHECK_FALSE(m[0].within(5));
  CHECK(m[1].correct());
  CHECK_FALSE(m[2].correct());
  CHECK(m[2].majority == -1);
  CHECK_FALSE(m[2].within(1000));
}

TEST_CASE("smoothing replaces isolated labels by the local majority", "[pipeline]") {
  std::vector<pipeline::online_decision> ds(9);
  const int labels[] = {-1, 1, 1, 2, 1, 0, 1, -1, 3};
  for (std::size_t i = 0; i < ds.size(); ++i) ds[i].label = labels[i];
  const auto s = pipeline::smooth_decisions(ds, 1);
  const int expected[] = {-1, 1, 1, 1, 1, 1, 1, -1, 3};
  for (std::size_t i = 0; i < ds.size(); ++i) CHECK(s[i].label == expected[i]);
  CHECK(pipeline::smooth_decisions(ds, 0)[3].label == 2);
}
