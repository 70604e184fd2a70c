// The recorded field figures (studies/field_reference.h): the compiled-in
// record is studies/records/bonner.toml as written; a record with a bad,
// misspelt or missing key is refused naming the file, the place and the key;
// a study's text names its field preset.
#include <fstream>
#include <sstream>
#include <string>

#include <gtest/gtest.h>

#include "studies/diagnostics.h"
#include "studies/field_reference.h"

namespace fs = fracmap::study;

namespace {

std::string file_text(const std::string& path) {
  std::ifstream in(path);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// The error message of parsing `text`, empty when it parses.
std::string error_of(const std::string& text) {
  try {
    fs::parse_field_reference(text, "rec.toml");
  } catch (const fs::InputError& e) {
    return e.what();
  }
  return {};
}

const char* kGood = R"(
[source]
reference = "somewhere"
scene = "bonner-field"
[record]
events_located = 10
events_upper_layer = 6
events_lower_layer = 4
mw_min = -1
mw_max = 1.5
treating_pressure_max_MPa = 70
injection_hours = 2
)";

}  // namespace

TEST(FieldReference, TheCompiledRecordIsTheFileAsWritten) {
  const fs::FieldReference* r = fs::find_field_reference("bonner-field");
  ASSERT_NE(r, nullptr);
  const fs::FieldReference file =
      fs::parse_field_reference(file_text(FRACMAP_RECORDS_DIR "/bonner.toml"), "studies/records/bonner.toml");
  EXPECT_EQ(r->file, "studies/records/bonner.toml");
  EXPECT_EQ(r->events_located, 1066);
  EXPECT_EQ(r->events_upper_layer + r->events_lower_layer, r->events_located);
  EXPECT_EQ(r->mw_min, file.mw_min);
  EXPECT_EQ(r->mw_max, file.mw_max);
  EXPECT_EQ(r->treating_pressure_max_Pa, 77e6);
  EXPECT_EQ(r->injection_s, 3 * 3600.0);
  EXPECT_EQ(r->reference, file.reference);
  EXPECT_EQ(fs::find_field_reference("zhou2008-lab"), nullptr);
}

TEST(FieldReference, BadRecordsAreRefusedNamingTheKey) {
  EXPECT_EQ(error_of(kGood), "");
  auto with = [](const std::string& from, const std::string& to) {
    std::string t = kGood;
    t.replace(t.find(from), from.size(), to);
    return t;
  };
  const std::string misspelt = error_of(with("mw_max", "mw_maximum"));
  EXPECT_NE(misspelt.find("rec.toml:10:"), std::string::npos) << misspelt;
  EXPECT_NE(misspelt.find("unknown key 'mw_maximum' in [record]"), std::string::npos) << misspelt;
  EXPECT_NE(misspelt.find("[record] mw_max is missing"), std::string::npos) << misspelt;
  EXPECT_NE(error_of(with("events_located = 10", "events_located = 10.5")).find("events_located must be an integer"),
            std::string::npos);
  EXPECT_NE(error_of(with("\"bonner-field\"", "\"bonner\"")).find("scene 'bonner' is not a preset"),
            std::string::npos);
  EXPECT_NE(error_of(with("mw_min = -1", "mw_min = 2")).find("mw_min 2 is above mw_max 1.5"), std::string::npos);
  EXPECT_NE(error_of("[record]\nevents_located = 1\n").find("missing table [source]"), std::string::npos);
}

TEST(FieldReference, AStudysTextNamesItsFieldPreset) {
  EXPECT_EQ(fs::scene_preset_of("[study]\nname = \"b\"\nscene = \"bonner-field\"\n"), "bonner-field");
  EXPECT_EQ(fs::scene_preset_of("preset = \"bonner-field\"\nfidelity = \"draft\"\n"), "bonner-field");
  EXPECT_EQ(fs::scene_preset_of("[study]\nscene = \"scenes/mine.toml\"\n"), "");
  EXPECT_EQ(fs::scene_preset_of("[study\n"), "");
  EXPECT_TRUE(fs::names_scene_file("[study]\nscene = \"scenes/mine.toml\"\n"));
  EXPECT_FALSE(fs::names_scene_file("[study]\nscene = \"bonner-field\"\n"));
  EXPECT_FALSE(fs::names_scene_file("preset = \"bonner-field\"\n"));
  EXPECT_TRUE(fs::is_field_preset("bonner-field"));
  EXPECT_FALSE(fs::is_field_preset("zhou2008-lab"));
  EXPECT_FALSE(fs::is_field_preset(""));
}
