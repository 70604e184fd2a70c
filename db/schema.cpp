#include "db/schema.h"

#include <sqlite3.h>
#include <unistd.h>

#include <filesystem>

#include <fmt/format.h>

#include "db/scene_json.h"

namespace fracmap::db {

namespace {

// Version 1: the tables. STRICT so a wrong type is an error, not a silent
// conversion; NaN binds as NULL, so NOT NULL also keeps non-finite values out.
// Units: SI; energies and moments are per metre of out-of-plane thickness.
constexpr const char* kMigration1 = R"sql(
CREATE TABLE study_texts (
  text_id INTEGER PRIMARY KEY,
  text TEXT NOT NULL UNIQUE               -- a study file, verbatim
) STRICT;

CREATE TABLE studies (
  name TEXT PRIMARY KEY,
  text_id INTEGER NOT NULL REFERENCES study_texts(text_id),  -- current text
  created_utc TEXT NOT NULL,
  updated_utc TEXT NOT NULL
) STRICT;

CREATE TABLE runs (
  run_id TEXT PRIMARY KEY,                -- hash of the resolved scene + model version
  scene_json TEXT NOT NULL CHECK (json_valid(scene_json)),  -- resolved scene, SI
  status TEXT NOT NULL DEFAULT 'pending'
    CHECK (status IN ('pending', 'running', 'done', 'failed', 'interrupted')),
  reason TEXT,                            -- why failed / interrupted
  attempts INTEGER NOT NULL DEFAULT 0,    -- times marked running
  study TEXT,                             -- study it last ran under
  study_text_id INTEGER REFERENCES study_texts(text_id),  -- that study's text then
  wall_s REAL,
  simulated_time_s REAL,
  steps INTEGER,
  particles INTEGER,
  model_version TEXT,
  git_commit TEXT,
  compiler TEXT,
  libraries_json TEXT CHECK (libraries_json IS NULL OR json_valid(libraries_json)),
  host TEXT,
  threads INTEGER,
  peak_memory_bytes INTEGER,
  created_utc TEXT NOT NULL,
  started_utc TEXT,
  finished_utc TEXT
) STRICT;
CREATE INDEX runs_status ON runs(status);

CREATE TABLE points (
  study TEXT NOT NULL REFERENCES studies(name) ON DELETE CASCADE,
  idx INTEGER NOT NULL,                   -- position in the expanded run list
  axes_json TEXT NOT NULL CHECK (json_valid(axes_json)),  -- axis values, study units
  run_id TEXT NOT NULL REFERENCES runs(run_id),
  PRIMARY KEY (study, idx)
) STRICT;
CREATE INDEX points_run_id ON points(run_id);

CREATE TABLE outcomes (
  run_id TEXT NOT NULL REFERENCES runs(run_id) ON DELETE CASCADE,
  prefracture INTEGER NOT NULL,           -- index into the scene's prefractures
  class TEXT NOT NULL CHECK (class IN ('cross', 'dilate', 'arrest', 'not_reached')),
  subtype TEXT,                           -- cross: single / multiple / offset
  induced_cracks_beyond INTEGER NOT NULL,
  reach_beyond_m REAL NOT NULL,
  strands INTEGER NOT NULL,
  offset_m REAL,
  pressurised_fraction REAL NOT NULL,
  fluid_volume_m3 REAL NOT NULL,
  band_tensile_cracks INTEGER NOT NULL,
  band_shear_cracks INTEGER NOT NULL,
  slip_m REAL NOT NULL,
  reach_time_s REAL,                      -- NULL: never reached
  breakdown_pressure_Pa REAL,             -- NULL: no breakdown
  max_pressure_Pa REAL NOT NULL,
  injected_volume_m3 REAL NOT NULL,
  mass_balance_error REAL,
  energy_balance_error REAL,
  cracks_tensile INTEGER NOT NULL,
  cracks_shear INTEGER NOT NULL,
  metrics_json TEXT CHECK (metrics_json IS NULL OR json_valid(metrics_json)),
  PRIMARY KEY (run_id, prefracture)
) STRICT;

CREATE TABLE cracks (
  run_id TEXT NOT NULL REFERENCES runs(run_id) ON DELETE CASCADE,
  seq INTEGER NOT NULL,
  time_s REAL NOT NULL,
  x_m REAL NOT NULL,
  y_m REAL NOT NULL,
  angle_rad REAL NOT NULL,
  size_m REAL NOT NULL,
  energy_J REAL NOT NULL,
  type TEXT NOT NULL CHECK (type IN ('tensile', 'shear')),
  in_band INTEGER NOT NULL CHECK (in_band IN (0, 1)),
  a INTEGER NOT NULL,
  b INTEGER NOT NULL,
  bond INTEGER NOT NULL,
  PRIMARY KEY (run_id, seq)
) STRICT, WITHOUT ROWID;

CREATE TABLE events (
  run_id TEXT NOT NULL REFERENCES runs(run_id) ON DELETE CASCADE,
  seq INTEGER NOT NULL,
  time_s REAL NOT NULL,
  x_m REAL NOT NULL,
  y_m REAL NOT NULL,
  duration_s REAL NOT NULL,
  n_cracks INTEGER NOT NULL,
  n_tensile INTEGER NOT NULL,
  n_shear INTEGER NOT NULL,
  m11 REAL NOT NULL,                      -- N*m per m, moment tensor at max M0
  m12 REAL NOT NULL,
  m22 REAL NOT NULL,
  m0_Nm_per_m REAL NOT NULL,
  mw REAL NOT NULL,
  type TEXT NOT NULL CHECK (type IN ('shear', 'explosive', 'implosive')),
  PRIMARY KEY (run_id, seq)
) STRICT, WITHOUT ROWID;

CREATE TABLE timeseries (
  run_id TEXT NOT NULL REFERENCES runs(run_id) ON DELETE CASCADE,
  seq INTEGER NOT NULL,
  t_s REAL NOT NULL,
  injection_pressure_Pa REAL NOT NULL,
  injected_volume_m3 REAL NOT NULL,
  cracks_tensile INTEGER NOT NULL,
  cracks_shear INTEGER NOT NULL,
  events INTEGER NOT NULL,
  boundary_work_J REAL,                   -- energies NULL when not tracked
  fluid_work_J REAL,
  strain_J REAL,
  kinetic_J REAL,
  damping_J REAL,
  friction_J REAL,
  released_J REAL,
  PRIMARY KEY (run_id, seq)
) STRICT, WITHOUT ROWID;

CREATE TABLE snapshots (
  run_id TEXT NOT NULL REFERENCES runs(run_id) ON DELETE CASCADE,
  seq INTEGER NOT NULL,
  time_s REAL NOT NULL,
  kind TEXT NOT NULL,                     -- what the payload shows, e.g. 'state'
  encoding TEXT NOT NULL CHECK (encoding IN ('json', 'binary')),
  payload ANY NOT NULL CHECK (
    (encoding = 'json' AND typeof(payload) = 'text' AND json_valid(payload)) OR
    (encoding = 'binary' AND typeof(payload) = 'blob')),
  PRIMARY KEY (run_id, seq)
) STRICT;
)sql";

// Version 2: views that match the report. Built from the scene JSON paths
// in scene_json.h, so the C++ and the SQL agree on one spelling.
// SQLite column names are case-insensitive: sigma_H_MPa and sigma_h_MPa
// would be one name (the second silently renamed "sigma_h_MPa:1", and a
// query for sigma_h_MPa would get sigma_H). Hence sigma_Hmax_MPa and
// sigma_hmin_MPa; neither matches a lookup of the other.
// with_cell: the cell column of version 5.
std::string interaction_views(bool with_cell) {
  using namespace scene_json;
  // Scene value of the pre-fracture an outcome is about (0 for a run with
  // no outcome yet, so pending and failed cells still have coordinates).
  auto pf = [](const char* key) {
    return fmt::format(
        "json_extract(r.scene_json, '{}[' || COALESCE(o.prefracture, 0) || '].{}')",
        kPrefractures, key);
  };
  auto sc = [](const char* path) { return fmt::format("json_extract(r.scene_json, '{}')", path); };
  // Rounded so that 30 deg and 13 MPa read back as 30 and 13, not 29.999...;
  // cast because canonical JSON may write 2.0 as 2.
  return fmt::format(R"sql(
CREATE VIEW interaction_map AS
SELECT
  p.study AS study,
  p.idx AS point,{cell}
  round({theta} * 57.29577951308232, 9) AS theta_deg,
  round({sH} / 1e6, 9) AS sigma_Hmax_MPa,
  round({sh} / 1e6, 9) AS sigma_hmin_MPa,
  round(({sH} - {sh}) / 1e6, 9) AS dsigma_MPa,
  CAST({alpha} AS REAL) AS alpha,
  CAST({beta} AS REAL) AS beta,
  CAST({seed} AS INTEGER) AS seed,
  {fidelity} AS fidelity,
  COALESCE(o.prefracture, 0) AS prefracture,
  o.class AS class,
  o.subtype AS subtype,
  r.status AS status,
  r.run_id AS run_id
FROM points p
JOIN runs r ON r.run_id = p.run_id
LEFT JOIN outcomes o ON o.run_id = r.run_id;

CREATE VIEW study_status AS
SELECT p.study AS study, r.status AS status, count(DISTINCT r.run_id) AS runs
FROM points p JOIN runs r ON r.run_id = p.run_id
GROUP BY p.study, r.status;
)sql",
                     fmt::arg("theta", pf(kTheta)), fmt::arg("alpha", pf(kAlpha)),
                     fmt::arg("beta", pf(kBeta)), fmt::arg("sH", sc(kSigmaH)),
                     fmt::arg("sh", sc(kSigmaLowerH)), fmt::arg("seed", sc(kSeed)),
                     fmt::arg("fidelity", sc(kFidelity)),
                     fmt::arg("cell", with_cell ? "\n  p.cell AS cell," : ""));
}

std::string migration2() { return interaction_views(false); }

struct Identity {
  std::int64_t application_id;
  std::int64_t user_version;
  std::int64_t objects;  // entries in sqlite_schema
};

Identity read_identity(Connection& db) {
  return {db.query_int("PRAGMA application_id"), db.query_int("PRAGMA user_version"),
          db.query_int("SELECT count(*) FROM sqlite_schema")};
}

bool is_fresh(const Identity& id) {
  return id.application_id == 0 && id.user_version == 0 && id.objects == 0;
}

// Refuses files that are not ours or are newer than this binary.
void check_identity(const std::string& path, const Identity& id, bool allow_fresh) {
  if (is_fresh(id)) {
    if (allow_fresh) return;
    throw SchemaError(fmt::format("'{}' is an empty database, not yet initialised by fracmap", path));
  }
  if (id.application_id != kApplicationId) {
    throw SchemaError(fmt::format(
        "'{}' is not a fracmap database (application_id {:#010x}, expected {:#010x})", path,
        static_cast<std::uint32_t>(id.application_id),
        static_cast<std::uint32_t>(kApplicationId)));
  }
  if (id.user_version > schema_version()) {
    throw SchemaError(fmt::format(
        "'{}' has schema version {}, newer than this fracmap knows ({}); use a newer fracmap",
        path, id.user_version, schema_version()));
  }
  if (id.user_version < 1) {
    throw SchemaError(fmt::format("'{}' has no fracmap schema (user_version {})", path,
                                  id.user_version));
  }
}

void migrate(Connection& db, int target) {
  for (;;) {
    // Identity is re-read inside the write lock: another process may have
    // migrated the file since we looked.
    db.exec("BEGIN IMMEDIATE");
    try {
      Identity id = read_identity(db);
      if (!is_fresh(id)) check_identity(db.path(), id, false);
      if (id.user_version >= target) {
        db.exec("COMMIT");
        return;
      }
      if (is_fresh(id)) db.exec(fmt::format("PRAGMA application_id = {}", kApplicationId));
      auto v = static_cast<std::size_t>(id.user_version);
      try {
        db.exec(migrations()[v]);
      } catch (const Error& e) {
        // The file's tables are not those of the version it states (its
        // user_version was set by hand, or it was not made by fracmap).
        throw SchemaError(fmt::format(
            "'{}' says schema version {} (of {} this fracmap knows), but its tables do not match that "
            "version: upgrading it to version {} failed ({}); was its user_version changed by hand?",
            db.path(), v, schema_version(), v + 1, e.what()));
      }
      db.exec(fmt::format("PRAGMA user_version = {}", v + 1));
      db.exec("COMMIT");
    } catch (...) {
      sqlite3_exec(db.handle(), "ROLLBACK", nullptr, nullptr, nullptr);
      throw;
    }
  }
}

}  // namespace

// Version 3: run-level results, one row per done run. Before, they lived
// only on the outcomes rows (one per pre-fracture), so a run without a
// pre-fracture kept no breakdown pressure. A table of its own, not columns
// on runs, so that queries joining runs and outcomes keep unambiguous
// column names; the outcomes columns of the same names stay.
constexpr const char* kMigration3 = R"sql(
CREATE TABLE run_results (
  run_id TEXT PRIMARY KEY REFERENCES runs(run_id) ON DELETE CASCADE,
  breakdown_pressure_Pa REAL,             -- borehole; NULL: no injection
  max_pressure_Pa REAL,                   -- borehole; NULL: no injection
  injected_volume_m3 REAL,                -- per metre; NULL: no injection
  mass_balance_error REAL,                -- relative
  energy_balance_error REAL,              -- relative
  cracks_tensile INTEGER NOT NULL,
  cracks_shear INTEGER NOT NULL,
  events INTEGER NOT NULL                 -- stored events (finite magnitude)
) STRICT;
)sql";

// Version 4: class 'undecided' (docs/decisions/0016): reached, but no
// class had its evidence when the run ended; the fluid's accounting and
// the stop time of a run until decided on run_results. SQLite cannot change a CHECK
// in place: the table is rebuilt and the views that read it are dropped
// and made again around it.
std::string migration4() {
  std::string table(kMigration1);
  const auto from = table.find("CREATE TABLE outcomes (");
  const auto to = table.find(") STRICT;", from) + std::string_view(") STRICT;").size();
  std::string create = table.substr(from, to - from);
  const std::string old_check = "CHECK (class IN ('cross', 'dilate', 'arrest', 'not_reached'))";
  create.replace(create.find(old_check), old_check.size(),
                 "CHECK (class IN ('cross', 'dilate', 'arrest', 'not_reached', 'undecided'))");
  create.replace(0, std::string_view("CREATE TABLE outcomes").size(), "CREATE TABLE outcomes_v4");
  // And the fluid's own accounting on run_results (docs/decisions/0015):
  // NULL for runs stored before it.
  const std::string fluid =
      "ALTER TABLE run_results ADD COLUMN fluid_at_walls_m3 REAL;\n"       // sealed: fluid at the walls
      "ALTER TABLE run_results ADD COLUMN fluid_enclosed_m3 REAL;\n"       // pores closed off at P = 0
      "ALTER TABLE run_results ADD COLUMN borehole_relocations INTEGER;\n" // rebuilds that re-found it
      "ALTER TABLE run_results ADD COLUMN cavitation INTEGER;\n"           // 1: pressure clamped at 0
      "ALTER TABLE run_results ADD COLUMN decided_at_s REAL;\n";           // until = decided: stop time
  return fluid + "DROP VIEW interaction_map;\nDROP VIEW study_status;\n" + create +
         "\nINSERT INTO outcomes_v4 SELECT * FROM outcomes;\nDROP TABLE outcomes;\n"
         "ALTER TABLE outcomes_v4 RENAME TO outcomes;\n" + migration2();
}

// Version 5: SLURM submissions (`fracmap slurm`, docs/decisions/0018): what
// each job array was asked to run, so that `slurm status` and `resubmit`
// find each run's task, shard database and log. Tables of their own only.
constexpr const char* kMigration5 = R"sql(
CREATE TABLE slurm_submissions (
  submission INTEGER PRIMARY KEY,
  job_id TEXT NOT NULL,                   -- the array job id sbatch --parsable printed
  study TEXT NOT NULL,                    -- the registered study name
  study_file TEXT NOT NULL,               -- absolute path the tasks read
  fidelity TEXT,                          -- run --fidelity; NULL: the study's own
  partition TEXT,                         -- NULL: the cluster's default
  time_limit TEXT,                        -- per task; NULL: the partition's default
  cpus_per_task INTEGER NOT NULL,         -- threads per run
  runs_per_task INTEGER NOT NULL,
  tasks INTEGER NOT NULL,                 -- array size
  shard_dir TEXT NOT NULL,                -- shards <job>_<task>.db, logs, exit codes
  script TEXT NOT NULL,                   -- the job script, verbatim
  resubmit_of INTEGER REFERENCES slurm_submissions(submission),
  submitted_utc TEXT NOT NULL
) STRICT;
CREATE TABLE slurm_tasks (
  submission INTEGER NOT NULL REFERENCES slurm_submissions(submission) ON DELETE CASCADE,
  task INTEGER NOT NULL,                  -- SLURM_ARRAY_TASK_ID
  shard TEXT NOT NULL,                    -- its shard database
  log TEXT NOT NULL,                      -- its standard output and error
  exit_file TEXT NOT NULL,                -- written with fracmap's exit code when it ends
  command TEXT NOT NULL,                  -- the exact fracmap run command
  PRIMARY KEY (submission, task)
) STRICT;
CREATE TABLE slurm_task_runs (
  submission INTEGER NOT NULL,
  task INTEGER NOT NULL,
  point INTEGER NOT NULL,                 -- study point index (run --points)
  run_id TEXT NOT NULL REFERENCES runs(run_id),
  PRIMARY KEY (submission, task, point),
  FOREIGN KEY (submission, task) REFERENCES slurm_tasks(submission, task) ON DELETE CASCADE
) STRICT;
CREATE INDEX slurm_task_runs_run_id ON slurm_task_runs(run_id);
)sql";

// Version 6: cells and stable numbers (docs/decisions/0019). A cell is a
// point of a study without its seed; its key is the resolved scene with the
// seed removed (json_remove, so the C++ side asks SQLite for the same text:
// Reader::cells_of_scenes, the writer). `cells` and `point_numbers` remember every number a study
// ever gave, so adding seeds or cells never renumbers a point, and a point
// dropped from the file and put back gets its old number. `points` gains
// the cell; existing files keep their point numbers, cells numbered in the
// order of their first point. Views: interaction_map gains the cell;
// point_axes (every axis, long form) and interaction_cells (class counts
// and fractions over the seeds of each cell) are new.
std::string migration6() {
  using namespace scene_json;
  const std::string cell_key = fmt::format("json_remove(r.scene_json, '{}')", kSeed);
  auto cls = [](const char* c) { return fmt::format("sum(class IS '{}')", c); };
  return fmt::format(R"sql(
CREATE TABLE cells (
  study TEXT NOT NULL REFERENCES studies(name) ON DELETE CASCADE,
  cell INTEGER NOT NULL,                  -- never reused within the study
  cell_key TEXT NOT NULL,                 -- the resolved scene without its seed
  axes_json TEXT NOT NULL CHECK (json_valid(axes_json)),  -- axis values, study units
  PRIMARY KEY (study, cell),
  UNIQUE (study, cell_key)
) STRICT;

CREATE TABLE point_numbers (
  study TEXT NOT NULL REFERENCES studies(name) ON DELETE CASCADE,
  run_id TEXT NOT NULL,
  point INTEGER NOT NULL,                 -- never reused within the study
  cell INTEGER NOT NULL,
  PRIMARY KEY (study, run_id),
  UNIQUE (study, point)
) STRICT;

INSERT INTO cells(study, cell, cell_key, axes_json)
SELECT f.study, row_number() OVER (PARTITION BY f.study ORDER BY f.first) - 1, f.cell_key,
       q.axes_json
FROM (SELECT p.study AS study, {key} AS cell_key, min(p.idx) AS first
      FROM points p JOIN runs r ON r.run_id = p.run_id
      GROUP BY p.study, {key}) f
JOIN points q ON q.study = f.study AND q.idx = f.first;

DROP VIEW interaction_map;
DROP VIEW study_status;
CREATE TABLE points_v6 (
  study TEXT NOT NULL REFERENCES studies(name) ON DELETE CASCADE,
  idx INTEGER NOT NULL,                   -- the point number (point_numbers)
  cell INTEGER NOT NULL,                  -- its cell (cells)
  axes_json TEXT NOT NULL CHECK (json_valid(axes_json)),  -- axis values, study units
  run_id TEXT NOT NULL REFERENCES runs(run_id),
  PRIMARY KEY (study, idx),
  FOREIGN KEY (study, cell) REFERENCES cells(study, cell)
) STRICT;
INSERT INTO points_v6(study, idx, cell, axes_json, run_id)
SELECT p.study, p.idx, c.cell, p.axes_json, p.run_id
FROM points p JOIN runs r ON r.run_id = p.run_id
JOIN cells c ON c.study = p.study AND c.cell_key = {key};
DROP TABLE points;
ALTER TABLE points_v6 RENAME TO points;
CREATE INDEX points_run_id ON points(run_id);
CREATE INDEX points_cell ON points(study, cell);
INSERT OR IGNORE INTO point_numbers(study, run_id, point, cell)
SELECT study, run_id, idx, cell FROM points;

{views}
CREATE VIEW point_axes AS
SELECT p.study AS study, p.idx AS point, p.cell AS cell, a.key AS axis, a.value AS value
FROM points p, json_each(p.axes_json) a;

CREATE VIEW interaction_cells AS
SELECT study, cell, prefracture, theta_deg, sigma_Hmax_MPa, sigma_hmin_MPa, dsigma_MPa, alpha,
  beta, fidelity,
  (SELECT c.axes_json FROM cells c WHERE c.study = g.study AND c.cell = g.cell) AS axes_json,
  runs, n_classified, n_cross, n_dilate, n_arrest, n_undecided, n_not_reached, n_failed,
  n_pending,
  CAST(n_cross AS REAL) / NULLIF(n_classified, 0) AS p_cross,
  CAST(n_dilate AS REAL) / NULLIF(n_classified, 0) AS p_dilate,
  CAST(n_arrest AS REAL) / NULLIF(n_classified, 0) AS p_arrest,
  CAST(n_undecided AS REAL) / NULLIF(n_classified, 0) AS p_undecided,
  CAST(n_not_reached AS REAL) / NULLIF(n_classified, 0) AS p_not_reached,
  -- NULL on a tie for the most runs or when no run has a class yet.
  CASE WHEN top = 0 OR (n_cross = top) + (n_dilate = top) + (n_arrest = top) +
                       (n_undecided = top) + (n_not_reached = top) > 1 THEN NULL
       WHEN n_cross = top THEN 'cross' WHEN n_dilate = top THEN 'dilate'
       WHEN n_arrest = top THEN 'arrest' WHEN n_undecided = top THEN 'undecided'
       ELSE 'not_reached' END AS majority,
  CAST(top AS REAL) / NULLIF(n_classified, 0) AS agreement
FROM (SELECT study, cell, prefracture, min(theta_deg) AS theta_deg,
        min(sigma_Hmax_MPa) AS sigma_Hmax_MPa, min(sigma_hmin_MPa) AS sigma_hmin_MPa,
        min(dsigma_MPa) AS dsigma_MPa, min(alpha) AS alpha, min(beta) AS beta,
        min(fidelity) AS fidelity, count(DISTINCT run_id) AS runs,
        count(class) AS n_classified, {cross} AS n_cross, {dilate} AS n_dilate,
        {arrest} AS n_arrest, {undecided} AS n_undecided, {not_reached} AS n_not_reached,
        sum(class IS NULL AND status = 'failed') AS n_failed,
        sum(class IS NULL AND status <> 'failed') AS n_pending,
        max({cross}, {dilate}, {arrest}, {undecided}, {not_reached}) AS top
      FROM interaction_map GROUP BY study, cell, prefracture) g;
)sql",
                     fmt::arg("key", cell_key), fmt::arg("views", interaction_views(true)),
                     fmt::arg("cross", cls("cross")), fmt::arg("dilate", cls("dilate")),
                     fmt::arg("arrest", cls("arrest")), fmt::arg("undecided", cls("undecided")),
                     fmt::arg("not_reached", cls("not_reached")));
}

// Version 7: the field figures of a run (issue 21, docs/decisions/0026),
// one row per done run whose scene injects against a pre-fracture (the
// fault, the first one; engine/field_metrics.h defines each figure), its
// magnitude-frequency table, and the view field_runs that puts them beside
// the study's points. Tables of their own: runs stored before keep none
// (run them again to have them). Fluid volumes are m^3 per metre of
// thickness at zero pressure; magnitudes from M0 per metre (2D).
std::string migration7() {
  using namespace scene_json;
  return fmt::format(R"sql(
CREATE TABLE field_results (
  run_id TEXT PRIMARY KEY REFERENCES runs(run_id) ON DELETE CASCADE,
  fault_class TEXT NOT NULL
    CHECK (fault_class IN ('cross', 'dilate', 'arrest', 'not_reached', 'undecided')),
  events INTEGER NOT NULL,                -- every clustered event, zero-moment ones included
  events_shear INTEGER NOT NULL,
  events_explosive INTEGER NOT NULL,
  events_implosive INTEGER NOT NULL,
  events_with_mw INTEGER NOT NULL,        -- finite magnitude: the run's rows in events
  shear_share REAL NOT NULL,              -- shear over all events; 0 without events
  mw_min REAL,                            -- NULL: no finite magnitude
  mw_max REAL,
  b_mc REAL,                              -- completeness by maximum curvature; NULL: no events
  b_events INTEGER NOT NULL,              -- events at or above b_mc - 0.05
  b_value REAL,                           -- Aki-Utsu; NULL: under 50 events above b_mc
  b_sigma REAL,                           -- its standard error (Shi and Bolt)
  b_a REAL,                               -- log10 N at b_mc
  max_pressure_Pa REAL NOT NULL,          -- borehole
  injected_volume_m3 REAL NOT NULL,
  injection_start_s REAL NOT NULL,        -- crack and event times are this plus injected time
  half_length_cracks_m REAL NOT NULL,     -- along x from the borehole centre: farthest injection crack off the bands
  half_length_events_m REAL NOT NULL,     -- farthest event centroid
  half_length_fluid_m REAL NOT NULL,      -- farthest pore above sigma_h at the end
  events_beyond_fault INTEGER NOT NULL,   -- centroids past the fault's band, away from the borehole
  fault_fluid_m3 REAL NOT NULL,           -- fluid gained by the fault band's pores
  beyond_fault_fluid_m3 REAL NOT NULL,    -- fluid gained past the band (its line extended)
  leaked_fluid_m3 REAL NOT NULL,          -- their sum: leaked through the fault
  leaked_share REAL NOT NULL              -- leaked over injected
) STRICT;

CREATE TABLE field_magnitudes (
  run_id TEXT NOT NULL REFERENCES runs(run_id) ON DELETE CASCADE,
  bin INTEGER NOT NULL,                   -- 0: the lowest
  mw REAL NOT NULL,                       -- bin centre, bins of 0.1
  count INTEGER NOT NULL,                 -- events in [mw - 0.05, mw + 0.05)
  cumulative INTEGER NOT NULL,            -- events at or above mw - 0.05
  PRIMARY KEY (run_id, bin)
) STRICT, WITHOUT ROWID;

CREATE VIEW field_runs AS
SELECT p.study AS study, p.idx AS point, p.cell AS cell, p.axes_json AS axes_json,
  CAST(json_extract(r.scene_json, '{seed}') AS INTEGER) AS seed,
  json_extract(r.scene_json, '{fidelity}') AS fidelity, r.status AS status, r.wall_s AS wall_s, f.*
FROM points p
JOIN runs r ON r.run_id = p.run_id
JOIN field_results f ON f.run_id = r.run_id;
)sql",
                     fmt::arg("seed", kSeed), fmt::arg("fidelity", kFidelity));
}

// Version 8: the scene file a study's `scene` names, verbatim (a row of
// study_texts, as the study file is), so that what the study ran on is known
// from the database alone: the report finds the preset a scene file starts
// from (its field section, docs/decisions/0033). NULL: the scene is a
// preset, or the study was registered before version 8 (registering it
// again, e.g. `fracmap run` once more, fills it in).
constexpr const char* kMigration8 = R"sql(
ALTER TABLE studies ADD COLUMN scene_text_id INTEGER REFERENCES study_texts(text_id);
)sql";

const std::vector<std::string>& migrations() {
  static const std::vector<std::string> list = {kMigration1, migration2(), kMigration3, migration4(),
                                                kMigration5, migration6(), migration7(), kMigration8};
  return list;
}

int schema_version() { return static_cast<int>(migrations().size()); }

Connection open_for_write(const std::string& path, const WriteOptions& options) {
  int target = options.target_version < 0 ? schema_version() : options.target_version;
  if (target > schema_version()) {
    throw Error(fmt::format("schema version {} is unknown to this binary", target));
  }
  Connection db(path, SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE);
  sqlite3_busy_timeout(db.handle(), options.busy_timeout_ms);
  // Check before touching anything, so a foreign file is left as it was.
  check_identity(path, read_identity(db), true);
  std::string mode = db.query_text("PRAGMA journal_mode = WAL");
  if (mode != "wal") {
    throw Error(fmt::format("'{}': cannot switch to WAL mode (journal_mode is {})", path, mode));
  }
  // NORMAL is safe against corruption in WAL; only the last commits can be
  // lost on power failure (not on a process kill), and the runner redoes them.
  db.exec("PRAGMA synchronous = NORMAL");
  db.exec("PRAGMA foreign_keys = ON");
  migrate(db, target);
  return db;
}

Connection open_read_only(const std::string& path, int busy_timeout_ms) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) {
    throw NotFound(fmt::format("database '{}' not found", path));
  }
  // A database in a folder this process cannot write: WAL mode keeps its
  // -shm index beside the file, so a plain read-only open fails there. With
  // no write-ahead log pending the file is whole and is opened immutable; a
  // pending log cannot be read without a writable folder.
  const std::filesystem::path file(path);
  const std::filesystem::path folder = file.has_parent_path() ? file.parent_path() : std::filesystem::path(".");
  if (::access(folder.c_str(), W_OK) != 0) {
    const std::string wal = path + "-wal";
    if (std::filesystem::is_regular_file(wal, ec) && std::filesystem::file_size(wal, ec) > 0) {
      throw Error(fmt::format(
          "database '{}' is in a folder this process cannot write and has a write-ahead log ({}) "
          "that SQLite reads only from a writable folder: copy the database with its -wal file to one",
          path, wal));
    }
    Connection db = Connection::open_immutable(path);
    check_identity(path, read_identity(db), false);
    return db;
  }
  Connection db(path, SQLITE_OPEN_READONLY);
  sqlite3_busy_timeout(db.handle(), busy_timeout_ms);
  check_identity(path, read_identity(db), false);
  return db;
}

}  // namespace fracmap::db
