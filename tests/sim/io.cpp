// SPDX-License-Identifier: MIT
// tests/sim/io.cpp -- file readers (every malformed-input path), the firmware header, replay.
#include <doctest/doctest.h>

#include <bdd/detector.hpp>
#include <bdd/sim/io.hpp>
#include <bdd/sim/replay.hpp>
#include <cmath>

using namespace bdd::sim;

TEST_CASE("Q-table reader: numbers in rows - comma or blank separated") {
  q_table q;
  std::string error;
  REQUIRE(parse_q_table("# a comment\n1, 2 ,3\n\n4 5 6\n", "q.csv", q, error));
  CHECK(q.states == 2);
  CHECK(q.actions == 3);
  CHECK(q.values == std::vector<double>{1, 2, 3, 4, 5, 6});
  CHECK(format_q_table(q) == "1,2,3\n4,5,6\n");
}

TEST_CASE("Q-table reader: every malformed input names the file - the line and the problem") {
  q_table q;
  std::string error;
  CHECK_FALSE(parse_q_table("", "q.csv", q, error));
  CHECK(error == "q.csv: empty file (no Q-table rows)");
  CHECK_FALSE(parse_q_table("# only a comment\n\n", "q.csv", q, error));
  CHECK(error == "q.csv: empty file (no Q-table rows)");
  CHECK_FALSE(parse_q_table("1,2\n3\n", "q.csv", q, error));
  CHECK(error == "q.csv:2: expected 2 columns (as on the first row), found 1");
  CHECK_FALSE(parse_q_table("1,abc\n", "q.csv", q, error));
  CHECK(error == "q.csv:1: column 2: 'abc' is not a number");
  CHECK_FALSE(parse_q_table("1,,2\n", "q.csv", q, error));
  CHECK(error == "q.csv:1: column 2: '' is not a number");
  CHECK_FALSE(parse_q_table("1,nan\n", "q.csv", q, error));
  CHECK(error == "q.csv:1: column 2: Q-hat entries must be finite");
  CHECK_FALSE(parse_q_table("1,2x\n", "q.csv", q, error));
  // found by the fuzzer: a line of a vertical tab (or form feed) alone was a row of no columns
  CHECK_FALSE(parse_q_table("\v\n", "q.csv", q, error));
  CHECK(error == "q.csv: empty file (no Q-table rows)");
  REQUIRE(parse_q_table("\f1 2\v\n\v\n3\v4\n", "q.csv", q, error));
  CHECK(q.values == std::vector<double>{1, 2, 3, 4});
  // Wider or longer than any detector takes: refused at the first row too wide, the first row too many.
  std::string wide = "0";
  for (int k = 1; k < 257; ++k) wide += ",0";
  CHECK_FALSE(parse_q_table(wide + "\n", "q.csv", q, error));
  CHECK(error == "q.csv:1: 257 columns: a Q-table has at most 256 actions");
  REQUIRE(parse_q_table(wide.substr(2) + "\n", "q.csv", q, error));
  CHECK(q.actions == 256);
  std::string tall;
  for (int k = 0; k < 65536; ++k) tall += "1\n";
  REQUIRE(parse_q_table(tall, "q.csv", q, error));
  CHECK(q.states == 65536);
  CHECK_FALSE(parse_q_table(tall + "# a comment\n2\n", "q.csv", q, error));
  CHECK(error == "q.csv:65538: more than 65536 rows: a Q-table has at most that many states");
  CHECK_FALSE(read_q_table("/nonexistent/q.csv", q, error));
  CHECK(error == "/nonexistent/q.csv: cannot open for reading");
}

TEST_CASE("trajectory reader: every malformed input names the file - the line and the problem") {
  std::vector<transition_record> t;
  std::string error;
  REQUIRE(parse_trajectory("# x,u,r,x_next\n0,1,2.5,1\n1 0 -1 0\n1,0,nan,0\n", "t.csv", 2, 2, t, error));
  CHECK(t.size() == 3);
  CHECK(t[0].r == 2.5);
  CHECK(t[1].x == 1);
  CHECK(std::isnan(t[2].r));  // left for the detector to refuse
  CHECK(t[2].line == 4);
  CHECK_FALSE(parse_trajectory("", "t.csv", 2, 2, t, error));
  CHECK(error == "t.csv: empty file (no transitions)");
  CHECK_FALSE(parse_trajectory("0,1,2\n", "t.csv", 2, 2, t, error));
  CHECK(error == "t.csv:1: expected 4 columns (x, u, r, x_next), found 3");
  CHECK_FALSE(parse_trajectory("0,1,2,1,5\n", "t.csv", 2, 2, t, error));
  CHECK(error == "t.csv:1: expected 4 columns (x, u, r, x_next), found 5");
  CHECK_FALSE(parse_trajectory("0,1,two,1\n", "t.csv", 2, 2, t, error));
  CHECK(error == "t.csv:1: r: 'two' is not a number");
  CHECK_FALSE(parse_trajectory("0,-1,2,1\n", "t.csv", 2, 2, t, error));
  CHECK(error == "t.csv:1: u: '-1' is not a non-negative integer");
  CHECK_FALSE(parse_trajectory("0.5,1,2,1\n", "t.csv", 2, 2, t, error));
  CHECK(error == "t.csv:1: x: '0.5' is not a non-negative integer");
  CHECK_FALSE(parse_trajectory("0,0,1,0\n2,1,2,1\n", "t.csv", 2, 2, t, error));
  CHECK(error == "t.csv:2: x = 2 is out of range: the Q-table has 2 states");
  CHECK_FALSE(parse_trajectory("0,0,1,7\n", "t.csv", 2, 2, t, error));
  CHECK(error == "t.csv:1: x_next = 7 is out of range: the Q-table has 2 states");
  CHECK_FALSE(parse_trajectory("0,2,1,0\n", "t.csv", 2, 2, t, error));
  CHECK(error == "t.csv:1: u = 2 is out of range: the Q-table has 2 actions");
  CHECK_FALSE(read_trajectory("/nonexistent/t.csv", 2, 2, t, error));
  CHECK(error == "/nonexistent/t.csv: cannot open for reading");
}

TEST_CASE("replay's verdict equals the in-process detector's on the same trajectory") {
  q_table q{3, 2, {1.0, 2.0, 0.5, 0.25, 2.0, 1.0}};
  std::vector<transition_record> records;
  std::uint64_t s = 99;
  for (std::size_t k = 0; k < 500; ++k) {
    s = s * 6364136223846793005ull + 1442695040888963407ull;
    records.push_back(
        {(s >> 33) % 3, (s >> 40) % 2, (s >> 50) % 3, static_cast<double>((s >> 20) % 1000) / 500.0, k + 1});
  }
  records.push_back({0, 0, 1, std::nan(""), 501});  // refused by the detector, counted
  const double q_arr[3][2] = {{1.0, 2.0}, {0.5, 0.25}, {2.0, 1.0}};
  for (auto arith : {arithmetic::f64, arithmetic::f32, arithmetic::q16_16}) {
    replay_result r;
    std::string error;
    REQUIRE(replay(q, records, 0.5, 0.3, arith, 100, r, error));
    auto check_against = [&](auto detector) {
      using traits = bdd::numeric_traits<typename decltype(detector)::value_type>;
      // as replay does: a refused record is counted, not fatal
      for (const auto& t : records) (void)detector.update(t.x, t.u, traits::from_double(t.r), t.x_next);
      const auto v = detector.check();
      CHECK(r.verdict.raised == v.breach);
      CHECK(r.verdict.statistic == traits::to_double(v.statistic));
      CHECK(r.verdict.x == v.x);
      CHECK(r.verdict.u == v.u);
      CHECK(r.cells_kept == v.cells_kept);
      CHECK(r.verdict.samples == v.samples);
      CHECK(r.alarm.raised == detector.breached());
      CHECK(r.alarm.samples == detector.alarm().sample);
    };
    if (arith == arithmetic::f64) check_against(bdd::detector<3, 2, double>::from_double(q_arr, 0.5, 0.3, 100));
    if (arith == arithmetic::f32) check_against(bdd::detector<3, 2, float>::from_double(q_arr, 0.5, 0.3, 100));
    if (arith == arithmetic::q16_16) check_against(bdd::detector<3, 2, bdd::q16_16>::from_double(q_arr, 0.5, 0.3, 100));
    CHECK(r.verdict.samples == 500);
    REQUIRE(r.rejected.size() == 1);
    CHECK(r.rejected[0].first == "reward_not_finite");
    CHECK(r.rejected[0].second == 1);
    CHECK(format_replay(r).find("rejected_reward_not_finite=1\n") != std::string::npos);
  }
  // sequential mode: the same as the in-process sequential detector, diagnostics included
  {
    replay_mode mode;
    mode.sequential = true;
    mode.sigma = 1.0;
    mode.alpha = 0.05;
    replay_result r;
    std::string error;
    REQUIRE(replay(q, records, 0.5, 0.01, arithmetic::f64, 0, r, error, mode));
    bdd::sequential_options o;
    o.sigma = 1.0;
    o.alpha = 0.05;
    auto d = bdd::detector<3, 2, double, bdd::sequential_threshold<double>>::from_double(q_arr, 0.5, 0.01, 0, o);
    for (const auto& t : records) (void)d.update(t.x, t.u, t.r, t.x_next);  // as replay does
    CHECK(r.alarm.raised == d.breached());
    CHECK(r.alarm.samples == d.alarm().sample);
    CHECK(r.alarm.statistic == d.alarm().statistic);
    CHECK(r.alarm.threshold == d.alarm().threshold);
    CHECK(r.verdict.raised == d.check().breach);
    if (r.alarm.raised) CHECK(format_replay(r).find("alarm_threshold=") != std::string::npos);
  }
  // any shape within the monitors' limits runs; one beyond them is refused with a message
  q_table wide{1, 300, std::vector<double>(300, 0.0)};
  replay_result r;
  std::string error;
  CHECK_FALSE(replay(wide, records, 0.5, 0.3, arithmetic::f64, 0, r, error));
  CHECK(error.find("1x300") != std::string::npos);
  CHECK(replay_shape_supported(11, 3));
  CHECK(replay_shape_supported(17, 1));
  CHECK(replay_shape_supported(500, 6));
  CHECK(replay_shape_supported(256, 16));
  CHECK(replay_shape_supported(65536, 256));
  CHECK_FALSE(replay_shape_supported(65537, 1));
  CHECK_FALSE(replay_shape_supported(1, 257));
  CHECK_FALSE(replay_shape_supported(0, 3));
}

TEST_CASE("the firmware headers keep any provenance inside their comment - escaped byte by byte") {
  q_table q{1, 1, {1.0}};
  // a backslash last (it would continue the // line), a newline, "*/", the trigraph ??/, '%', a
  // control byte and a byte beyond ASCII
  const std::string provenance = std::string("mdp=a*/b ?") + "?/ 50% \x01\xC3\xA9\n#error injected\\";
  const std::string cpp = format_firmware_header(q, 0.4, 0.25, "exported", provenance);
  const std::string c = format_firmware_c_header(q, 0.4, 0.25, "exported", provenance);
  const std::string encoded = "mdp=a%2A/b %3F%3F/ 50%25 %01%C3%A9%0A#error injected%5C";
  CHECK(cpp.find("// Generated by bdd-sim train: " + encoded + "\n") == 0);
  CHECK(c.find("/* Generated by bdd-sim train: " + encoded + "\n") == 0);
  CHECK(cpp.find("\n#error") == std::string::npos);
  REQUIRE(c.find("*/") != std::string::npos);
  CHECK(c.find("*/") == c.rfind("*/"));  // the comment's own end only
}

TEST_CASE("the firmware header holds the tables - each Q16.16 value rounded once") {
  q_table q{1, 2, {1.5, -0.1}};
  const std::string h = format_firmware_header(q, 0.4, 0.25, "exported", "test");
  CHECK(h.find("namespace exported {") != std::string::npos);
  CHECK(h.find("inline constexpr double q_hat[1][2] = {\n    {1.5, -0.10000000000000001},\n};") != std::string::npos);
  CHECK(h.find("{98304, -6554}") != std::string::npos);         // -0.1 * 65536 = -6553.6 -> -6554
  CHECK(h.find("bound_q16_16 = 22938;") != std::string::npos);  // 0.35 * 65536 = 22937.6
  // gamma * V-hat = 0.4 * 1.5 = 0.6: 39321.6 -> 39322, rounded once from double
  CHECK(h.find("discounted_value_q16_16[1] = {39322};") != std::string::npos);
  CHECK(h.find("#include <cstdint>") != std::string::npos);
}
