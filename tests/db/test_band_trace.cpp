// The band trace's JSON payload (db/band_trace.h): a round trip keeps every
// array, the per-bin peaks of rules 3 among them (decision 0028); a model-7
// payload without peaks reads with none, so the classifier reads bin means;
// model 9's side motion (slip, opening per bin) round-trips and is optional.
#include <sqlite3.h>

#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "db/band_trace.h"

namespace fracmap::db {
namespace {

std::vector<engine::BandSample> two_samples() {
  std::vector<engine::BandSample> t(2);
  for (std::size_t s = 0; s < 2; ++s) {
    t[s].time = 0.5 + static_cast<double>(s);
    t[s].injected_volume = 1e-6 * static_cast<double>(s + 1);
    t[s].borehole_pressure = 7.25e6;
    t[s].pressure = {1e6, 2.5e6, 0.0};
    t[s].volume = {1e-7, 2e-7, 0.0};
    t[s].fluid = {1e-7, 2.1e-7, 0.0};
    t[s].peak = {1.5e6, 9.0e6 + static_cast<double>(s), 0.0};
    t[s].slip = {0.0, 1.25e-6 * static_cast<double>(s), -3e-7};
    t[s].opening = {2e-7, 0.0, 5e-6};
  }
  return t;
}

Connection store(const std::string& payload) {
  Connection c(":memory:", SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE);
  c.exec("CREATE TABLE snapshots (run_id TEXT, seq INTEGER, time_s REAL, kind TEXT, encoding TEXT, payload ANY)");
  Statement ins(c, "INSERT INTO snapshots VALUES ('r', 1, 1.5, ?1, 'json', ?2)");
  ins.bind(1, kSnapshotKindBandTrace).bind(2, payload);
  ins.step();
  return c;
}

TEST(BandTrace, RoundTripKeepsThePeaks) {
  const std::vector<engine::BandSample> t = two_samples();
  Connection c = store(band_trace_json(0, t));
  const std::vector<engine::BandSample> back = read_band_trace(c, "r", 0);
  ASSERT_EQ(back.size(), 2u);
  for (std::size_t s = 0; s < 2; ++s) {
    EXPECT_EQ(back[s].time, t[s].time);
    EXPECT_EQ(back[s].injected_volume, t[s].injected_volume);
    EXPECT_EQ(back[s].borehole_pressure, t[s].borehole_pressure);
    EXPECT_EQ(back[s].pressure, t[s].pressure);
    EXPECT_EQ(back[s].volume, t[s].volume);
    EXPECT_EQ(back[s].fluid, t[s].fluid);
    EXPECT_EQ(back[s].peak, t[s].peak);
    EXPECT_EQ(back[s].slip, t[s].slip);
    EXPECT_EQ(back[s].opening, t[s].opening);
  }
  EXPECT_TRUE(read_band_trace(c, "r", 1).empty());  // no such pre-fracture
}

// A one-sample, two-bin payload as model 7 wrote it (no peak_Pa), with
// `more` appended (",\"key\":[...]" members).
std::string model7_payload(const std::string& more = "") {
  return "{\"prefracture\":0,\"bins\":2,\"samples\":1,\"t_s\":[0.5],\"injected_m3\":[1e-6],"
         "\"borehole_Pa\":[7e6],\"pressure_Pa\":[1e6,2e6],\"volume_m3\":[1e-7,2e-7],\"fluid_m3\":[]" +
         more + "}";
}

TEST(BandTrace, AModel7TraceHasNoPeaks) {
  Connection c = store(model7_payload());
  const std::vector<engine::BandSample> back = read_band_trace(c, "r", 0);
  ASSERT_EQ(back.size(), 1u);
  EXPECT_TRUE(back[0].peak.empty());
  EXPECT_TRUE(back[0].slip.empty());
  EXPECT_TRUE(back[0].opening.empty());
  EXPECT_EQ(back[0].pressure, (std::vector<double>{1e6, 2e6}));
  EXPECT_EQ(engine::bin_reading(back[0], 1), 2e6);  // the bin mean, as rules 2 read it
}

TEST(BandTrace, PeaksOfAnotherLengthAreRefused) {
  Connection c = store(model7_payload(",\"peak_Pa\":[3e6]"));
  EXPECT_THROW(read_band_trace(c, "r", 0), Error);
}

TEST(BandTrace, SlipWithoutOpeningIsRefused) {
  Connection c = store(model7_payload(",\"peak_Pa\":[3e6,1e6],\"slip_m\":[1e-6,0],\"opening_m\":[]"));
  EXPECT_THROW(read_band_trace(c, "r", 0), Error);
}

}  // namespace
}  // namespace fracmap::db
