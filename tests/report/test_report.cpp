// The report module: snapshot payload round trip, analytic criteria, the
// HTML report of a small study (well-formed, figures present, one map
// symbol per run), headless Chromium rendering, and the VTK export.
#include <sys/wait.h>

#include <algorithm>
#include <cctype>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <regex>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "db/schema.h"
#include "report/criteria.h"
#include "report/figures.h"
#include "report/report.h"
#include "tests/report/report_fixtures.h"

namespace fracmap::report::test {
namespace {

namespace fs = std::filesystem;
using db::test::read_bytes;
using db::test::TempDir;

std::size_t count_of(const std::string& hay, const std::string& needle) {
  std::size_t n = 0;
  for (std::size_t p = hay.find(needle); p != std::string::npos; p = hay.find(needle, p + 1)) ++n;
  return n;
}

// Well-formedness of XHTML-style markup: every element closed in order,
// attributes quoted, entities valid. Returns the problems found.
std::vector<std::string> markup_problems(const std::string& s) {
  std::vector<std::string> problems;
  std::vector<std::string> stack;
  std::size_t i = 0;
  auto line_of = [&](std::size_t pos) {
    return 1 + std::count(s.begin(), s.begin() + static_cast<std::ptrdiff_t>(pos), '\n');
  };
  while (i < s.size() && problems.size() < 10) {
    char c = s[i];
    if (c == '&') {
      static const std::regex entity("^&([a-zA-Z]+|#[0-9]+|#x[0-9a-fA-F]+);");
      std::smatch m;
      std::string rest = s.substr(i, 12);
      if (!std::regex_search(rest, m, entity)) {
        problems.push_back(fmt::format("line {}: bare '&'", line_of(i)));
      }
      ++i;
      continue;
    }
    if (c != '<') {
      if (c == '>') problems.push_back(fmt::format("line {}: bare '>'", line_of(i)));
      ++i;
      continue;
    }
    if (s.compare(i, 4, "<!--") == 0) {
      auto e = s.find("-->", i);
      if (e == std::string::npos) problems.push_back("unterminated comment");
      i = e == std::string::npos ? s.size() : e + 3;
      continue;
    }
    if (s.compare(i, 2, "<!") == 0) {
      i = s.find('>', i) + 1;
      continue;
    }
    bool closing = s.compare(i, 2, "</") == 0;
    std::size_t j = i + (closing ? 2 : 1);
    std::size_t name_end = j;
    while (name_end < s.size() && (std::isalnum(static_cast<unsigned char>(s[name_end])) ||
                                   s[name_end] == '-' || s[name_end] == ':')) {
      ++name_end;
    }
    std::string name = s.substr(j, name_end - j);
    if (name.empty()) {
      problems.push_back(fmt::format("line {}: '<' not starting a tag", line_of(i)));
      ++i;
      continue;
    }
    // Scan to the tag end, skipping quoted attribute values.
    std::size_t k = name_end;
    char quote = 0;
    for (; k < s.size(); ++k) {
      if (quote) {
        if (s[k] == quote) quote = 0;
        if (s[k] == '<') problems.push_back(fmt::format("line {}: '<' in attribute", line_of(k)));
      } else if (s[k] == '"' || s[k] == '\'') {
        quote = s[k];
      } else if (s[k] == '=') {
        if (k + 1 < s.size() && s[k + 1] != '"' && s[k + 1] != '\'') {
          problems.push_back(fmt::format("line {}: unquoted attribute in <{}>", line_of(k), name));
        }
      } else if (s[k] == '>') {
        break;
      }
    }
    if (k >= s.size()) {
      problems.push_back(fmt::format("unterminated tag <{}>", name));
      break;
    }
    bool self_closing = s[k - 1] == '/';
    if (closing) {
      if (stack.empty() || stack.back() != name) {
        problems.push_back(fmt::format("line {}: </{}> closes <{}>", line_of(i), name,
                                       stack.empty() ? "nothing" : stack.back()));
      } else {
        stack.pop_back();
      }
    } else if (!self_closing) {
      stack.push_back(name);
      if (name == "style" || name == "script") {  // raw text up to the closing tag
        auto e = s.find("</" + name, k);
        if (e == std::string::npos) problems.push_back("unterminated " + name);
        i = e == std::string::npos ? s.size() : e;
        continue;
      }
    }
    i = k + 1;
  }
  for (const auto& open : stack) problems.push_back(fmt::format("<{}> never closed", open));
  return problems;
}

int run_shell(const std::string& cmd) {
  int rc = std::system(cmd.c_str());
  return WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
}

bool have(const char* tool) {
  return run_shell(fmt::format("command -v {} >/dev/null 2>&1", tool)) == 0;
}

// --- snapshot payload -----------------------------------------------------

TEST(SnapshotPayload, RoundTripsEverySection) {
  engine::Snapshot s = make_snapshot(0.8, 0.5, 1.3e7);
  db::SnapshotExtras ex = make_extras(s, true);
  db::SnapshotRecord rec = db::snapshot_record(s, ex);
  EXPECT_EQ(rec.kind, "state");
  EXPECT_TRUE(rec.binary);
  db::StateSnapshot d = db::decode_snapshot(rec.payload);
  EXPECT_EQ(d.state.time, s.time);
  EXPECT_EQ(d.state.cracks, s.cracks);
  EXPECT_EQ(d.state.x, s.x);
  EXPECT_EQ(d.state.y, s.y);
  EXPECT_EQ(d.state.radius, s.radius);
  EXPECT_EQ(d.state.vx, s.vx);
  EXPECT_EQ(d.state.vy, s.vy);
  EXPECT_EQ(d.state.pressure, s.pressure);
  EXPECT_EQ(d.state.in_band, s.in_band);
  EXPECT_TRUE(d.extras.has_centre);
  EXPECT_EQ(d.extras.centre_x, 0.075);
  EXPECT_EQ(d.extras.bonds, ex.bonds);
  ASSERT_EQ(d.extras.domains.size(), ex.domains.size());
  EXPECT_EQ(d.extras.domains[1].pressure, ex.domains[1].pressure);
  // Without extras: no sections, no centre.
  db::StateSnapshot plain = db::decode_snapshot(db::encode_snapshot(s));
  EXPECT_FALSE(plain.extras.has_centre);
  EXPECT_TRUE(plain.extras.bonds.empty());
  EXPECT_EQ(plain.state.x.size(), s.x.size());
}

TEST(SnapshotPayload, RejectsMalformedBytes) {
  engine::Snapshot s = make_snapshot(0.1, 0.5, 1e7);
  std::string bytes = db::encode_snapshot(s, make_extras(s, true));
  EXPECT_THROW(db::decode_snapshot(bytes.substr(0, bytes.size() - 1)), db::SnapshotError);
  EXPECT_THROW(db::decode_snapshot(bytes + "x"), db::SnapshotError);
  std::string bad = bytes;
  bad[0] = 'X';
  EXPECT_THROW(db::decode_snapshot(bad), db::SnapshotError);
  EXPECT_THROW(db::decode_snapshot(""), db::SnapshotError);
  engine::Snapshot uneven = s;
  uneven.pressure.pop_back();
  EXPECT_THROW(db::encode_snapshot(uneven), db::SnapshotError);
  db::SnapshotExtras wild;
  wild.bonds.push_back({0, static_cast<std::uint32_t>(s.x.size())});
  EXPECT_THROW(db::encode_snapshot(s, wild), db::SnapshotError);
}

// --- criteria ---------------------------------------------------------------

TEST(Criteria, MatchPhysicsSection6) {
  SceneParams scene;
  scene.friction = 0.5;
  scene.bond_tensile_mean = 1.9339554404817514e7;  // the lab/fast calibrated set
  scene.bond_shear_mean = 1.4412450294664132 * 1.9339554404817514e7;
  scene.contact_modulus = 7.6493416609516277e9;
  CriteriaInputs in = criteria_inputs(scene, 0.5, {});
  EXPECT_DOUBLE_EQ(in.T0, 6.4);
  EXPECT_NE(in.T0_source.find("lab/fast"), std::string::npos);
  EXPECT_DOUBLE_EQ(in.cohesion, 0.5 * 1.4412450294664132 * 6.4);
  EXPECT_DOUBLE_EQ(in.blanton_b, 1.0);
  // Renshaw-Pollard: sigma_H/(T0 + sigma_h) equals the threshold on the line.
  double sh = 3.0, ds = renshaw_pollard_dsigma(in, sh);
  EXPECT_NEAR((sh + ds) / (in.T0 + sh), (0.35 + 0.35 / 0.5) / 1.06, 1e-12);
  // Blanton at 90 deg: dsigma > T0; none where the denominator is >= 0.
  EXPECT_NEAR(*blanton_dsigma(in, 90.0), in.T0, 1e-9);
  EXPECT_FALSE(blanton_dsigma(in, 10.0).has_value());
  // Warpinski-Teufel: on the lines, p = sigma_n (opening) and |tau| = c + mu (sigma_n - p).
  for (double th : {20.0, 45.0, 60.0}) {
    double t = th * kPi / 180.0;
    double d_open = *wt_opening_dsigma(in, th);
    EXPECT_NEAR(d_open * std::sin(t) * std::sin(t), in.net_pressure, 1e-9);
  }
  CriteriaOptions o;
  o.net_pressure_MPa = 0.5;
  CriteriaInputs in2 = criteria_inputs(scene, 1.0, o);
  double d_slip = *wt_slip_dsigma(in2, 30.0);
  double t = 30.0 * kPi / 180.0;
  double sigma_n_minus_p = d_slip * std::sin(t) * std::sin(t) - in2.net_pressure;
  EXPECT_NEAR(0.5 * d_slip * std::sin(2 * t), in2.cohesion + in2.mu_f * sigma_n_minus_p, 1e-9);
  EXPECT_FALSE(wt_slip_dsigma(in2, 70.0).has_value());  // beyond atan(1/mu_f)
}

// --- the report ---------------------------------------------------------------

struct Built {
  std::string html;
  fs::path dir;
  std::size_t runs;
  ReportSummary summary;
};

Built build(const TempDir& tmp) {
  Built b;
  std::string db_path = tmp.file("study.db");
  b.runs = write_study(db_path);
  ReportOptions o;
  o.db_path = db_path;
  o.study = "mini";
  o.out_dir = tmp.file("out");
  o.png_scale = 1.0;
  b.summary = build_report(o);
  b.dir = tmp.file("out");
  b.html = read_bytes(b.summary.index_html);
  return b;
}

TEST(Report, HtmlIsWellFormedWithEveryFigureAndOneSymbolPerRun) {
  TempDir tmp;
  Built b = build(tmp);
  ASSERT_FALSE(b.html.empty());
  auto problems = markup_problems(b.html);
  EXPECT_TRUE(problems.empty()) << fmt::format("{}", fmt::join(problems, "\n"));

  // Every referenced file exists and is a PNG.
  std::regex ref(R"re((?:href|src)="([^"#][^"]*)")re");
  std::size_t refs = 0;
  for (auto it = std::sregex_iterator(b.html.begin(), b.html.end(), ref);
       it != std::sregex_iterator(); ++it) {
    fs::path f = b.dir / (*it)[1].str();
    ++refs;
    ASSERT_TRUE(fs::is_regular_file(f)) << f;
    EXPECT_EQ(read_bytes(f.string()).substr(1, 3), "PNG") << f;
  }
  EXPECT_EQ(refs, b.summary.figures);
  // Map panels (2: alpha 0.5 and 1); 8 runs with outcomes: two snapshot
  // panels, events, pressure and cracks against time; the failed run (no
  // snapshot): events, pressure and cracks against time.
  EXPECT_EQ(b.summary.figures, 2u + 8u * 5u + 3u);
  // Each run with something to draw sets its figures side by side.
  EXPECT_EQ(count_of(b.html, "<div class=\"run-figures\">"), 9u);

  // One symbol per stored run, each class marked, failed and pending distinct.
  EXPECT_EQ(count_of(b.html, "class=\"map-symbol\""), b.runs);
  EXPECT_EQ(b.summary.map_symbols, b.runs);
  std::map<std::string, std::size_t> want = {{"cross", 4}, {"dilate", 2}, {"arrest", 1},
                                             {"not_reached", 1}, {"failed", 1}, {"pending", 2}};
  for (const auto& [cls, n] : want) {
    std::regex sym(fmt::format(R"(class="map-symbol" data-run="[^"]+" data-class="{}")", cls));
    auto found = static_cast<std::size_t>(
        std::distance(std::sregex_iterator(b.html.begin(), b.html.end(), sym),
                      std::sregex_iterator()));
    EXPECT_EQ(found, n) << cls;
  }
  for (std::size_t i = 0; i < b.runs; ++i) {
    EXPECT_NE(b.html.find(fmt::format("data-run=\"{}\"", point_run_id(i))), std::string::npos);
  }
  // Subtype letters, the criteria, the tables, units on the axes.
  for (const char* s : {">s</text>", ">m</text>", ">o</text>", "data-criterion=\"blanton\"",
                        "data-criterion=\"renshaw-pollard\"", "data-criterion=\"wt-opening\"",
                        "data-criterion=\"wt-slip\"", "Δσ = σH − σh (MPa)",
                        "approach angle θ (deg)", "The map as a table", "Metrics per run",
                        "Provenance", "4cc1181", "numerical: particle velocity above limit", "x (mm)",
                        "time since injection start t (s)", "borehole pressure (MPa)",
                        "measured T of calibrated set lab/fast"}) {
    EXPECT_NE(b.html.find(s), std::string::npos) << s;
  }
  // The per-run figures: the cracks over the pressure at each stored state
  // (each state's 40 cracks: 30 tensile, 10 shear), the events with their
  // tensors, the pressure-time plot with the breakdown and the arrival
  // marked. Per run with outcomes (8), the failed run (events, no state, no
  // outcome) and the run that never reached its pre-fracture (no arrival);
  // a panel's title is also its figure's label.
  for (const auto& [s, n] : std::vector<std::pair<const char*, std::size_t>>{
           {"Cracks and pressure at t = 0.4 s", 8u * 2u},
           {"Cracks and pressure at t = 0.8 s", 8u * 2u},
           {"tensile crack (30)", 8u * 2u},
           {"shear crack (10)", 8u * 2u},
           {"Events and their moment tensors", 9u},
           {"breakdown 14.2 MPa at t ≈ 0.4 s", 8u},
           {"arrival at the pre-fracture, t = 0.35 s", 7u}}) {
    EXPECT_EQ(count_of(b.html, s), n) << s;
  }
  // Tables in engineering units, numbers with three significant digits, no
  // JSON in a cell.
  for (const char* s : {"<th>breakdown p_b (MPa)</th>", "<th>arrival t_a (s)</th>", "<th>injected (mL/m)</th>",
                        "<th>reach beyond (mm)</th>", "<th>wall (s)</th>", "<th>peak memory (MiB)</th>",
                        "<td>14.2</td><td>14.9</td><td>0.800</td>", "<td>0.350</td>",
                        "<td class=\"t\">SQLite 3.40.1, cairo 1.16.0</td>", "<td>200</td>",
                        "<td class=\"t\">normal stress</td><td>9.50</td><td class=\"t\">MPa</td>",
                        "<td class=\"t\">arrival along</td><td>12.0</td><td class=\"t\">mm</td>",
                        "<td class=\"t\">final pressurised fraction</td><td>25.0</td><td class=\"t\">%</td>",
                        "<td class=\"t\">dilation time</td><td>—</td><td class=\"t\">s</td>",
                        "<td class=\"t\">reached</td><td class=\"t\">yes</td>",
                        "<td class=\"t\">far cracks</td><td>3</td>"}) {
    EXPECT_NE(b.html.find(s), std::string::npos) << s;
  }
  static const std::regex json_cell(R"(<td[^>]*>[^<]*[{\[][^<]*</td>)");
  std::smatch jm;
  EXPECT_FALSE(std::regex_search(b.html, jm, json_cell)) << jm.str();
  if (have("xmllint")) {
    EXPECT_EQ(run_shell(fmt::format("xmllint --noout '{}'", b.summary.index_html)), 0)
        << "xmllint (XML parser) rejects index.html";
  }
}

// Seeds and a second axis: one glyph per cell (a pie with its run count),
// one panel per viscosity named with the axis and unit, the laboratory's
// regions and the cells that differ from them, headings naming each run's cell.
TEST(Report, CellsAreOneGlyphAndEveryAxisHasPanels) {
  TempDir tmp;
  const std::string db_path = tmp.file("seeds.db");
  const std::size_t runs = write_seeds_study(db_path);
  ReportOptions o;
  o.db_path = db_path;
  o.study = "seeds";
  o.out_dir = tmp.file("out");
  o.png_scale = 1.0;
  const ReportSummary summary = build_report(o);
  const std::string html = read_bytes(summary.index_html);
  auto problems = markup_problems(html);
  EXPECT_TRUE(problems.empty()) << fmt::format("{}", fmt::join(problems, "\n"));
  EXPECT_EQ(runs, 12u);
  EXPECT_EQ(summary.map_symbols, 4u);
  EXPECT_EQ(count_of(html, "class=\"map-symbol\""), 4u);
  EXPECT_EQ(count_of(html, "data-runs=\"3\""), 4u);
  for (const char* s : {"data-class=\"arrest\" data-split=\"arrest:3\"",
                        "data-class=\"cross\" data-split=\"cross:2,dilate:1\"",
                        "data-class=\"dilate\" data-split=\"dilate:2,pending:1\"",
                        "data-class=\"cross\" data-split=\"cross:2,failed:1\""}) {
    EXPECT_EQ(count_of(html, s), 1u) << s;
  }
  // Two panels, each named by the axis with its unit.
  EXPECT_EQ(count_of(html, "Interaction map of seeds, panel"), 2u);
  EXPECT_NE(html.find("viscosity = 1 mPa·s"), std::string::npos);
  EXPECT_NE(html.find("viscosity = 135 mPa·s"), std::string::npos);
  EXPECT_NE(html.find("<th>axis viscosity_mPa_s</th>"), std::string::npos);
  // Laboratory (13, 3) MPa: theta 30 arrests, theta 90 crosses. The model's
  // cells that differ: theta 30 at 1 mPa*s (dilate).
  EXPECT_EQ(count_of(html, "class=\"lab-region\""), 2u);
  EXPECT_EQ(count_of(html, "class=\"lab-disagree\""), 1u);
  EXPECT_NE(html.find("data-lab=\"arrest\" data-model=\"dilate\""), std::string::npos);
  // Each run's heading names its cell and class.
  EXPECT_EQ(count_of(html, "<summary class=\"run-heading\">"), runs);
  EXPECT_NE(html.find("point 4, cell 1: θ = 90°, σH = 13 MPa, σh = 3 MPa, α = 0.5, β = 2, "
                      "viscosity = 135 mPa·s, seed 2 — <b>cross</b>"),
            std::string::npos);
  EXPECT_NE(html.find("seed 3 — <b>pending</b>"), std::string::npos);
}

// The breakdown's time on the samples: the highest before the first fall
// below 90 % of the breakdown pressure; a later, higher peak is not it.
TEST(Report, BreakdownTimeIsThePeakBeforeTheFirstFall) {
  std::vector<TimeRow> ts;
  const std::vector<std::pair<double, double>> samples = {{0.0, 0.0}, {1.0, 5e6},  {2.0, 10e6}, {3.0, 9.6e6},
                                                          {4.0, 10.5e6}, {5.0, 8e6}, {6.0, 12e6}};
  for (const auto& [t, p] : samples) ts.push_back({t, p, 0.0, 0, 0, 0});
  EXPECT_EQ(breakdown_time(ts, 10.5e6), 4.0);
  EXPECT_EQ(breakdown_time(ts, 20e6), std::nullopt);  // no sample reaches 90 % of it
  EXPECT_EQ(breakdown_time(ts, 0.0), std::nullopt);
  EXPECT_EQ(breakdown_time({}, 10e6), std::nullopt);
}

// Times in titles and keys read without an exponent; hours beside long ones.
TEST(Report, TimesReadWithoutExponents) {
  EXPECT_EQ(time_text(0.35), "0.35 s");
  EXPECT_EQ(time_text(12.0), "12 s");
  EXPECT_EQ(time_text(1500.0), "1500 s");
  EXPECT_EQ(time_text(10800.0), "10800 s (3 h)");
}

TEST(Report, AxisLabelsReadTheUnitSuffix) {
  EXPECT_EQ(axis_label("viscosity_mPa_s", "10"), "viscosity = 10 mPa·s");
  EXPECT_EQ(axis_label("injection.rate_mL_s", "2"), "injection.rate = 2 mL/s");
  EXPECT_EQ(axis_label("duration_s", "3"), "duration = 3 s");
  EXPECT_EQ(axis_label("pattern", "a"), "pattern = a");
  EXPECT_EQ(axis_label("stress_MPa", R"({"sigma_H":13,"sigma_h":3})"),
            "stress = sigma_H=13, sigma_h=3 MPa");
  EXPECT_EQ(lab_class(30, 13, 3), "arrest");
  EXPECT_EQ(lab_class(60, 10, 3), "cross");
  EXPECT_EQ(lab_class(90, 10, 5), "dilate");
  EXPECT_EQ(lab_class(45, 13, 3), std::nullopt);
}

// The same study at two fidelities: the "speed and accuracy" section compares
// the coarser one with the finer cell by cell.
TEST(Report, SpeedAndAccuracyComparesFidelities) {
  TempDir tmp;
  std::string db_path = tmp.file("study.db");
  write_study(db_path, "mini");                            // fast, the reference
  write_study(db_path, "mini@draft", "draft", {3, 4});     // two crossings become arrests
  ReportOptions o;
  o.db_path = db_path;
  o.study = "mini@draft";
  o.out_dir = tmp.file("out");
  o.png_scale = 1.0;
  ReportSummary s = build_report(o);
  std::string html = read_bytes(s.index_html);
  EXPECT_TRUE(markup_problems(html).empty());
  auto at = html.find("<section id=\"speed-accuracy\">");
  ASSERT_NE(at, std::string::npos);
  std::string sec = html.substr(at, html.find("</section>", at) - at);
  EXPECT_NE(sec.find("Reference: fidelity fast"), std::string::npos);
  // 8 done cells (failed and pending are left out), 6 with the same class.
  EXPECT_NE(sec.find("<td class=\"t\">draft</td><td>8</td>"), std::string::npos) << sec;
  EXPECT_NE(sec.find("<td>8</td><td>6 (75 %)</td>"), std::string::npos) << sec;
  EXPECT_NE(sec.find("<td>8</td><td>8 (100 %)</td>"), std::string::npos) << sec;  // fast itself
  // The difference map: the two crossings that became arrests ringed.
  EXPECT_NE(sec.find("Difference map mini@draft against mini"), std::string::npos);
  EXPECT_EQ(count_of(sec, "data-changed=\"1\""), 2u);
}

// The field section (docs/decisions/0026): a study of a field preset gets
// its stored field figures per run and the table against the recorded ones
// (studies/records/bonner.toml, compiled in) with those figures; a
// laboratory study gets none.
TEST(Report, FieldStudyHasTheFieldSectionAndTheRecordTable) {
  TempDir tmp;
  const std::string db_path = tmp.file("field.db");
  db::StudyRecord st{"field", "[study]\nname = \"field\"\nscene = \"bonner-field\"\nfidelity = \"fast\"\n", {}};
  const Cell c{60, 9.6, 6.3, "dilate", ""};
  st.points.push_back({0, 0, R"({"time_scale":3000})", point_run_id(0, "field"), scene(60, 9.6, 6.3, 0.5, 1)});
  db::RunRecord r = make_run_record(0, c, "field");
  db::FieldRecord f;
  f.fault_class = "undecided";
  f.events = 7;
  f.events_shear = 2;
  f.events_explosive = 4;
  f.events_implosive = 1;
  f.events_with_mw = 5;
  f.shear_share = 2.0 / 7.0;
  f.mw_min = -0.734;
  f.mw_max = 0.291;
  f.b_mc = -0.4;
  f.b_events = 5;
  f.max_pressure_Pa = 10.74e6;
  f.injected_volume_m3 = 10.8;
  f.injection_start_s = 0.3;
  f.half_length_cracks_m = 61.5;
  f.half_length_events_m = 58.0;
  f.half_length_fluid_m = 40.2;
  f.events_beyond_fault = 3;
  f.fault_fluid_m3 = 0.9;
  f.beyond_fault_fluid_m3 = 0.3;
  f.leaked_fluid_m3 = 1.2;
  f.leaked_share = 1.2 / 10.8;
  f.magnitudes = {{-0.7, 2, 5}, {-0.6, 0, 3}, {-0.5, 3, 3}};
  r.field = f;
  {
    db::Writer w(db_path);
    w.register_study(st).get();
    w.mark_running(point_run_id(0, "field"), "field", 1).get();
    w.write_run(std::move(r)).get();
    w.close();
  }
  write_study(db_path);  // and a laboratory study, "mini"
  ReportOptions o;
  o.db_path = db_path;
  o.out_dir = tmp.file("out");
  o.png_scale = 1.0;
  const ReportSummary summary = build_report(o);
  const std::string html = read_bytes(summary.index_html);
  EXPECT_TRUE(markup_problems(html).empty());
  EXPECT_NE(html.find("<h3 id=\"field-field\">Field figures</h3>"), std::string::npos);
  EXPECT_EQ(html.find("id=\"field-mini\""), std::string::npos) << "a laboratory study has no field section";
  const auto table_at = html.find("<table class=\"field-record\">");
  ASSERT_NE(table_at, std::string::npos);
  const std::string table = html.substr(table_at, html.find("</table>", table_at) - table_at);
  // One row: figure, unit, record, model.
  auto row = [&](const std::string& figure) {
    const auto at = table.find("<td class=\"t\">" + figure + "</td>");
    EXPECT_NE(at, std::string::npos) << figure;
    return at == std::string::npos ? std::string() : table.substr(at, table.find("</tr>", at) - at);
  };
  EXPECT_NE(row("located events").find("1066 (660 upper layer, 406 lower)</td><td>5 with a magnitude (7 clustered)"),
            std::string::npos) << row("located events");
  EXPECT_NE(row("shear / explosive / implosive events").find("not reported</td><td>2 / 4 / 1"), std::string::npos);
  EXPECT_NE(row("Mw, smallest").find("-0.93</td><td>-0.73"), std::string::npos) << row("Mw, smallest");
  EXPECT_NE(row("Mw, largest").find("1.15</td><td>0.29"), std::string::npos) << row("Mw, largest");
  EXPECT_NE(row("pressure, maximum").find("below 77 (treating pressure)</td><td>10.74 (borehole, effective)"),
            std::string::npos) << row("pressure, maximum");
  EXPECT_NE(row("leaked through the fault").find("<td>1.2 (11.1 %)"), std::string::npos)
      << row("leaked through the fault");
  EXPECT_NE(row("fault class").find("<td>undecided"), std::string::npos);
  EXPECT_NE(row("events beyond the fault").find("<td>3</td>"), std::string::npos);
  EXPECT_NE(row("Gutenberg-Richter b-value").find("— (5 events above Mc, 50 needed)"), std::string::npos);
  // Without a stored time scale the reader's 1 applies: the largest event's
  // caption gives the gap in both clocks alike (docs/decisions/0033).
  EXPECT_NE(html.find("at t = 0.4 s since the injection began, 0.08 s after the event (at 0.32 s): 0.08 s of "
                      "mechanical time at the time scale 1, 400 times the event's duration"),
            std::string::npos);
  // The per-run table, the magnitude table and the run's figures.
  EXPECT_NE(html.find("<table class=\"field-runs\">"), std::string::npos);
  EXPECT_NE(html.find("<table class=\"field-magnitudes\">"), std::string::npos);
  for (const char* what : {"events", "sources", "largest", "magnitudes"}) {
    EXPECT_TRUE(fs::is_regular_file(fs::path(tmp.file("out")) / "figures" /
                                    fmt::format("field-field-{}-{}.png", point_run_id(0, "field"), what)))
        << what;
  }
}

// A study whose scene is a scene file (docs/decisions/0033): the file is
// stored at registration (schema 8), so the report finds the preset it starts
// from and draws the field section against that preset's record. The same
// study registered without its scene file, as before schema 8, gets a note
// saying so instead. The largest event's caption says how far the state drawn
// is from the event, in injected and mechanical time, and the snapshot time
// that would keep a state at it.
TEST(Report, FieldStudyOnASceneFileIsRecognisedFromTheStoredFile) {
  TempDir tmp;
  const std::string db_path = tmp.file("slice.db");
  const std::string text = "[study]\nname = \"slice\"\nscene = \"scenes/slice.toml\"\n";
  // A field-scale slice (500 m) at the time scale 100.
  std::string json = scene(60, 9.6, 6.3, 0.5, 1);
  json.insert(1, R"("numerics":{"time_scale":100},)");
  json.replace(json.find(R"("width":0.15)"), 12, R"("width":500)");
  db::StudyRecord st{"slice", text, {}};
  st.scene_text = "preset = \"bonner-field\"\nfidelity = \"fast\"\n";
  st.points.push_back({0, 0, "{}", point_run_id(0, "slice"), json});
  db::RunRecord r = make_run_record(0, Cell{60, 9.6, 6.3, "dilate", ""}, "slice");
  db::FieldRecord f;
  f.fault_class = "undecided";
  f.events = 5;
  f.events_shear = 2;
  f.events_explosive = 3;
  f.events_with_mw = 5;
  f.shear_share = 0.4;
  f.mw_min = -0.6;
  f.mw_max = 0.2;
  f.b_mc = -0.6;
  f.b_events = 5;
  f.max_pressure_Pa = 10.8e6;
  f.injected_volume_m3 = 10.8;
  f.injection_start_s = 0.3;
  f.half_length_cracks_m = 50.0;
  f.half_length_events_m = 45.0;
  f.half_length_fluid_m = 40.0;
  f.leaked_fluid_m3 = 0.5;
  f.leaked_share = 0.5 / 10.8;
  f.magnitudes = {{-0.6, 5, 5}};
  r.field = f;
  {
    db::Writer w(db_path);
    w.register_study(st).get();
    w.mark_running(point_run_id(0, "slice"), "slice", 1).get();
    w.write_run(std::move(r)).get();
    w.close();
  }
  {
    db::Connection c = db::open_read_only(db_path);
    EXPECT_EQ(c.query_text("SELECT t.text FROM studies s JOIN study_texts t ON t.text_id = s.scene_text_id "
                           "WHERE s.name = 'slice'"),
              st.scene_text);
  }
  ReportOptions o;
  o.db_path = db_path;
  o.out_dir = tmp.file("out");
  o.png_scale = 1.0;
  std::string html = read_bytes(build_report(o).index_html);
  EXPECT_TRUE(markup_problems(html).empty());
  EXPECT_NE(html.find("<h3 id=\"field-slice\">Field figures</h3>"), std::string::npos);
  EXPECT_NE(html.find("The scene <code>bonner-field</code> is a field slice"), std::string::npos);
  const auto table_at = html.find("<table class=\"field-record\">");
  ASSERT_NE(table_at, std::string::npos) << "the record of the scene file's preset";
  EXPECT_NE(html.find("1066 (660 upper layer, 406 lower)</td><td>5 with a magnitude (5 clustered)", table_at),
            std::string::npos);
  // The largest event (the fixture's fifth, at 0.62 s: 0.32 s of injection,
  // 2e-4 s long, a window of 0.02 s at the time scale 100) against the state
  // at 0.4 s, the nearest of 0.4 and 0.8.
  EXPECT_NE(html.find("the stored state nearest the event, at t = 0.4 s since the injection began, 0.08 s after "
                      "the event (at 0.32 s): 0.0008 s of mechanical time at the time scale 100, 4 times the "
                      "event's duration, so the velocities are those of that state, not of the event's moment"),
            std::string::npos);
  EXPECT_NE(html.find("with 0.33 added to its <code>outputs.snapshot_times</code>"), std::string::npos);

  // Registered again without the scene file (as a study stored before
  // schema 8 is): no preset is known, and the report says why.
  st.scene_text.clear();
  {
    db::Writer w(db_path);
    w.register_study(st).get();
    w.close();
  }
  html = read_bytes(build_report(o).index_html);
  EXPECT_NE(html.find("<h3 id=\"field-slice\">Field figures</h3>"), std::string::npos);
  EXPECT_NE(html.find("registered before schema version 8"), std::string::npos);
  EXPECT_EQ(html.find("<table class=\"field-record\">"), std::string::npos);
}

// The largest-event figure states how far the stored state it draws is from
// the event, and knows a state within the event's window (docs/decisions/0033).
TEST(Report, LargestEventFigureSaysHowFarItsStateIsFromTheEvent) {
  RunDetail d;
  EventRow big;
  big.time_s = 10.3;  // 10 s after the injection began at 0.3 s
  big.x_m = big.y_m = 0.075;
  big.m11 = 1e3;
  big.m22 = -4e2;
  big.m0 = 1e3;
  big.mw = -4.0;
  big.type = "shear";
  big.duration_s = 1e-3;  // 1 s of injected time at the time scale 1000
  EventRow small = big;
  small.time_s = 2.3;
  small.mw = -5.0;
  d.events = {small, big};
  auto state = [](double t) { return db::StateSnapshot{make_snapshot(t, 60.0, 1e7), {}}; };
  auto texts = [](const Drawing& dr) {
    std::string out;
    for (const Item& it : dr.items()) {
      if (const Text* t = std::get_if<Text>(&it)) out += t->text + "\n";
    }
    return out;
  };
  const auto apart = largest_event_figure(d, {state(4.0), state(14.0)}, 0.3, 1000.0);
  ASSERT_TRUE(apart);
  EXPECT_DOUBLE_EQ(apart->state_time_s, 14.0);  // 4 s from the event, against 6
  EXPECT_NEAR(apart->event_time_s, 10.0, 1e-12);
  EXPECT_NEAR(apart->window_s, 1.0, 1e-12);
  EXPECT_NEAR(apart->gap_s(), 4.0, 1e-12);
  EXPECT_FALSE(apart->state_in_window());
  EXPECT_NE(texts(apart->drawing).find("state 4 s after it"), std::string::npos) << texts(apart->drawing);
  const auto within = largest_event_figure(d, {state(4.0), state(10.5), state(14.0)}, 0.3, 1000.0);
  ASSERT_TRUE(within);
  EXPECT_DOUBLE_EQ(within->state_time_s, 10.5);
  EXPECT_TRUE(within->state_in_window());
  EXPECT_NE(texts(within->drawing).find("state within the event"), std::string::npos);
  const auto before = largest_event_figure(d, {state(7.0)}, 0.3, 1000.0);
  ASSERT_TRUE(before);
  EXPECT_NE(texts(before->drawing).find("state 3 s before it"), std::string::npos);
}

// The magnitude-frequency plot draws the fit's line only with a b-value.
TEST(Report, MagnitudeFrequencyFitLineFollowsTheBValue) {
  const std::vector<MagnitudeRow> bins = {{-0.5, 60, 100}, {-0.4, 25, 40}, {-0.3, 15, 15}};
  auto dashed_lines = [](const Drawing& d) {
    std::vector<Line> out;
    for (const Item& it : d.items()) {
      if (const Line* l = std::get_if<Line>(&it); l != nullptr && !l->style.dash.empty()) out.push_back(*l);
    }
    return out;
  };
  const auto none = magnitude_frequency_figure(bins, std::nan(""), std::nan(""), std::nan(""));
  ASSERT_TRUE(none);
  EXPECT_TRUE(dashed_lines(*none).empty());
  const auto fit = magnitude_frequency_figure(bins, 1.0, 2.0, -0.5);
  ASSERT_TRUE(fit);
  const std::vector<Line> lines = dashed_lines(*fit);
  ASSERT_EQ(lines.size(), 2u);  // the fit and its legend entry
  const Line& l = lines.front();
  EXPECT_LT(l.y1, l.y2);  // log10 N falls with Mw (y is down on screen)
  EXPECT_GT(l.x2, l.x1);
  EXPECT_FALSE(magnitude_frequency_figure({}, 1.0, 2.0, -0.5).has_value());
}

TEST(Report, UnknownStudyIsAnInputError) {
  TempDir tmp;
  std::string db_path = tmp.file("study.db");
  write_study(db_path);
  ReportOptions o;
  o.db_path = db_path;
  o.study = "nope";
  o.out_dir = tmp.file("out");
  EXPECT_THROW(build_report(o), ReportError);
  o.db_path = tmp.file("missing.db");
  EXPECT_THROW(build_report(o), db::NotFound);
  EXPECT_FALSE(fs::exists(tmp.file("missing.db")));
}

TEST(Report, LeavesTheDatabaseBytesAlone) {
  TempDir tmp;
  std::string db_path = tmp.file("study.db");
  write_study(db_path);
  std::string before = db::test::file_hash(db_path);
  ReportOptions o;
  o.db_path = db_path;
  o.out_dir = tmp.file("out");  // every study
  o.png_scale = 1.0;
  ReportSummary s = build_report(o);
  EXPECT_EQ(s.studies, std::vector<std::string>{"mini"});
  EXPECT_EQ(db::test::file_hash(db_path), before);
}

// --- headless Chromium ----------------------------------------------------------

// The widths every page is checked at: a desktop window and a phone's.
constexpr int kDesktopWidth = 1400, kPhoneWidth = 390;

// What a page shows in headless Chromium at one width: a screenshot, then
// the DOM after load with a probe that records script, resource and console
// errors, and, with every <details> opened (each run's page), the page's
// width against the viewport's and the run headings' text.
struct Probe {
  std::size_t errors = 0, svgs = 0, symbols = 0, headings = 0;
  std::size_t multi = 0;  // glyphs of cells with several runs
  long inner = 0, client = 0, scroll = 0;  // window.innerWidth, documentElement clientWidth / scrollWidth
  std::string wide;  // elements reaching past the viewport outside a scroll box
  std::vector<std::string> heading_texts;
  std::string messages;
};

// Chromium's headless window is at least 500 px wide, so the page is framed:
// an iframe of exactly `width` px holds it, and the probe inside posts its
// findings to the frame's parent, which writes them into the DOM dumped.
Probe probe_in_chromium(const TempDir& tmp, const fs::path& index_html, int width) {
  Probe out;
  const std::string probe = R"(<script>
window.__errors = [];
window.addEventListener('error', function (e) {
  var t = e.target && (e.target.src || e.target.href);
  window.__errors.push('error: ' + (e.message || t || 'resource'));
}, true);
(function () { var ce = console.error; console.error = function () {
  window.__errors.push('console.error: ' + Array.prototype.join.call(arguments, ' '));
  ce.apply(console, arguments); }; })();
window.addEventListener('load', function () {
  var headings = Array.prototype.map.call(
    document.querySelectorAll('details > summary.run-heading'),
    function (s) { return s.textContent.replace(/\s+/g, ' ').trim(); });
  document.querySelectorAll('details').forEach(function (d) { d.open = true; });
  var de = document.documentElement, vw = de.clientWidth, wide = [];
  document.querySelectorAll('body *').forEach(function (e) {
    var r = e.getBoundingClientRect();
    if (r.width === 0 || (r.right <= vw + 0.5 && r.left >= -0.5)) return;
    for (var a = e.parentElement; a && a !== document.body; a = a.parentElement) {
      var ox = getComputedStyle(a).overflowX;
      if (ox === 'auto' || ox === 'scroll' || ox === 'hidden') return;  // scrolls in its own box
    }
    wide.push(e.tagName.toLowerCase() + (e.id ? '#' + e.id : '') +
              (typeof e.className === 'string' && e.className ? '.' + e.className : '') +
              '@' + Math.round(r.left) + '..' + Math.round(r.right));
  });
  var text = 'loaded errors=' + window.__errors.length + ' svgs=' +
    document.querySelectorAll('svg').length + ' symbols=' +
    document.querySelectorAll('g.map-symbol').length + ' multi=' +
    document.querySelectorAll('g.map-symbol:not([data-runs="1"])').length + ' headings=' +
    headings.length + ' inner=' + window.innerWidth + ' client=' + vw + ' scroll=' + de.scrollWidth +
    ' wide=[' + wide.slice(0, 8).join(' ') + '] ' + window.__errors.join(' | ') +
    '\nheading: ' + headings.join('\nheading: ') + '\nend\n';
  var p = document.createElement('pre'); p.id = 'fracmap-probe'; p.textContent = text;
  document.body.appendChild(p);
  if (window.parent !== window) window.parent.postMessage(text, '*'); });
</script>
)";
  std::string html = read_bytes(index_html.string());
  auto at = html.find("<meta charset=\"utf-8\"/>\n");
  EXPECT_NE(at, std::string::npos);
  if (at == std::string::npos) return out;
  html.insert(at + 24, probe);
  const fs::path dir = index_html.parent_path();
  const fs::path probe_html = dir / "probe.html", frame_html = dir / fmt::format("frame-{}.html", width);
  std::ofstream(probe_html) << html;
  std::ofstream(frame_html) << fmt::format(
      "<!DOCTYPE html>\n<html><head><meta charset=\"utf-8\"/><style>body {{ margin: 0; }}</style></head>"
      "<body><iframe src=\"probe.html\" style=\"border: 0; width: {}px; height: 1600px\"></iframe>"
      "<pre id=\"fracmap-frame\"></pre><script>window.addEventListener('message', function (e) {{"
      " document.getElementById('fracmap-frame').textContent = e.data; }});</script></body></html>\n",
      width);

  const std::string flags = fmt::format(
      "--headless --no-sandbox --disable-gpu --disable-quic --no-first-run --hide-scrollbars "
      "--disable-background-networking --disable-component-update --disable-sync "
      "--enable-logging=stderr --v=0 --window-size={},1600",
      std::max(width, 500) + 20);
  const fs::path shot = dir / fmt::format("shot-{}.png", width), dom = dir / fmt::format("dom-{}.html", width),
                 err1 = dir / fmt::format("shot-{}.log", width), err2 = dir / fmt::format("dom-{}.log", width);
  int rc = run_shell(fmt::format(
      "timeout 90 chromium {} --user-data-dir='{}' --screenshot='{}' 'file://{}' >/dev/null 2>'{}'",
      flags, tmp.file(fmt::format("profile1-{}", width)), shot.string(), fs::absolute(frame_html).string(),
      err1.string()));
  EXPECT_EQ(rc, 0) << read_bytes(err1.string());
  EXPECT_TRUE(fs::is_regular_file(shot)) << read_bytes(err1.string());
  std::string png = read_bytes(shot.string());
  EXPECT_EQ(png.substr(1, 3), "PNG");
  EXPECT_GT(png.size(), 20000u) << "screenshot suspiciously small";

  rc = run_shell(fmt::format(
      "timeout 90 chromium {} --user-data-dir='{}' --virtual-time-budget=5000 --dump-dom "
      "'file://{}' >'{}' 2>'{}'",
      flags, tmp.file(fmt::format("profile2-{}", width)), fs::absolute(frame_html).string(), dom.string(),
      err2.string()));
  EXPECT_EQ(rc, 0) << read_bytes(err2.string());
  const std::string text = read_bytes(dom.string());
  std::smatch m;
  std::regex result(
      R"(loaded errors=(\d+) svgs=(\d+) symbols=(\d+) multi=(\d+) headings=(\d+) inner=(\d+) client=(\d+) )"
      R"(scroll=(\d+) wide=\[([^\]]*)\]([^<\n]*)\n((?:heading: [^\n]*\n)*)end)");
  const bool found = std::regex_search(text, m, result);
  EXPECT_TRUE(found) << "probe did not report at width " << width << "; stderr:\n" << read_bytes(err2.string());
  if (found) {
    out.errors = std::stoul(m[1].str());
    out.svgs = std::stoul(m[2].str());
    out.symbols = std::stoul(m[3].str());
    out.multi = std::stoul(m[4].str());
    out.headings = std::stoul(m[5].str());
    out.inner = std::stol(m[6].str());
    out.client = std::stol(m[7].str());
    out.scroll = std::stol(m[8].str());
    out.wide = m[9].str();
    out.messages = m[10].str();
    std::istringstream lines(m[11].str());
    for (std::string line; std::getline(lines, line);) {
      // The DOM dump escapes the text as HTML.
      std::string t = line.substr(std::string("heading: ").size());
      for (const auto& [entity, c] : {std::pair{"&amp;", "&"}, std::pair{"&lt;", "<"}, std::pair{"&gt;", ">"}}) {
        for (auto p = t.find(entity); p != std::string::npos; p = t.find(entity, p + 1)) t.replace(p, std::strlen(entity), c);
      }
      out.heading_texts.push_back(t);
    }
  }
  // Console messages from the page itself (not Chromium's own noise).
  for (const fs::path& log : {err1, err2}) {
    std::istringstream lines(read_bytes(log.string()));
    for (std::string line; std::getline(lines, line);) {
      if (line.find("CONSOLE") != std::string::npos || line.find("Uncaught") != std::string::npos) {
        ADD_FAILURE() << log.filename() << ": " << line;
      }
    }
  }
  return out;
}

// At `width`: the viewport is that wide and nothing reaches past it (tables
// scroll inside their own box, figures shrink, text wraps), with every run's
// page open; each run's heading names its point, cell, coordinates, seed and class.
void expect_fits_and_headings_name_cells(const Probe& p, int width, std::size_t runs) {
  EXPECT_EQ(p.inner, width) << "the frame did not give the page the width asked for";
  EXPECT_EQ(p.client, width);
  EXPECT_LE(p.scroll, p.client) << "at " << width << " px the page is " << p.scroll
                                << " px wide; past the viewport: " << p.wide;
  EXPECT_TRUE(p.wide.empty()) << "at " << width << " px: " << p.wide;
  ASSERT_EQ(p.heading_texts.size(), runs);
  static const std::regex heading(
      "point [0-9]+, cell [0-9]+: θ = [-0-9.e+]+°, σH = [-0-9.e+]+ MPa, σh = [-0-9.e+]+ MPa, "
      "α = [-0-9.e+]+, β = [-0-9.e+]+(, [^—]+)?, seed [0-9]+ — "
      "(cross|dilate|arrest|undecided|not_reached|pending|running|failed|interrupted)(/[a-z_]+)?"
      "(, (cross|dilate|arrest|undecided|not_reached)(/[a-z_]+)?)*( \\([a-z]+\\))? run [0-9a-zA-Z_-]+");
  for (const std::string& t : p.heading_texts) EXPECT_TRUE(std::regex_match(t, heading)) << t;
}

TEST(ReportBrowser, RendersInHeadlessChromiumWithoutErrors) {
  if (!have("chromium")) {
    GTEST_SKIP() << "chromium is not installed (scripts/install_deps.sh --with-browser installs it)";
  }
  TempDir tmp;
  Built b = build(tmp);
  for (int width : {kDesktopWidth, kPhoneWidth}) {
    SCOPED_TRACE(fmt::format("width {} px", width));
    const Probe p = probe_in_chromium(tmp, b.summary.index_html, width);
    EXPECT_EQ(p.errors, 0u) << "page errors:" << p.messages;
    EXPECT_EQ(p.svgs, b.summary.figures);
    EXPECT_EQ(p.symbols, b.runs);  // one seed per cell: one marker per run, as before cells
    EXPECT_EQ(p.multi, 0u);
    EXPECT_EQ(p.headings, b.runs);
    expect_fits_and_headings_name_cells(p, width, b.runs);
  }
}

// Three seeds per cell and a viscosity axis: four cell glyphs of three runs
// each over two panels, a heading per run naming its cell.
TEST(ReportBrowser, CellGlyphsAndRunHeadingsRender) {
  if (!have("chromium")) {
    GTEST_SKIP() << "chromium is not installed (scripts/install_deps.sh --with-browser installs it)";
  }
  TempDir tmp;
  ReportOptions o;
  o.db_path = tmp.file("seeds.db");
  const std::size_t runs = write_seeds_study(o.db_path);
  o.study = "seeds";
  o.out_dir = tmp.file("out");
  o.png_scale = 1.0;
  const ReportSummary summary = build_report(o);
  for (int width : {kDesktopWidth, kPhoneWidth}) {
    SCOPED_TRACE(fmt::format("width {} px", width));
    const Probe p = probe_in_chromium(tmp, summary.index_html, width);
    EXPECT_EQ(p.errors, 0u) << "page errors:" << p.messages;
    EXPECT_EQ(p.svgs, summary.figures);
    EXPECT_EQ(p.symbols, 4u);
    EXPECT_EQ(p.multi, 4u);
    EXPECT_EQ(p.headings, runs);
    expect_fits_and_headings_name_cells(p, width, runs);
  }
}

}  // namespace
}  // namespace fracmap::report::test
