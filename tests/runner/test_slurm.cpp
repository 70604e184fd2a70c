// The pure parts of `fracmap slurm` (studies/slurm.h): task planning, the
// job script, the recorded commands, and the child-process helper. The
// cluster itself is exercised by slurm_cluster.sh.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>

#include "studies/slurm.h"

namespace fracmap::study::slurm {
namespace {

std::vector<db::TaskRun> runs(int n) {
  std::vector<db::TaskRun> out;
  for (int i = 0; i < n; ++i) out.push_back({i * 2, "run" + std::to_string(i)});
  return out;
}

ScriptOptions options() {
  ScriptOptions o;
  o.fracmap = "/opt/fracmap/bin/fracmap";
  o.study_file = "/data/it's a study.toml";  // a quote and blanks, quoted for bash
  o.study = "zhou2008@paper";
  o.main_db = "/data/main.db";
  o.fidelity = "paper";
  o.shard_dir = "/data/main.db.shards";
  o.cache_dir = "/data/main.db.cache/specimens";
  o.cpus_per_task = 4;
  o.numbering_db = "/data/main.db.shards/submit-1-9.points.db";
  return o;
}

TEST(Slurm, TasksTakeUpToKRunsInOrder) {
  const auto tasks = plan_tasks(runs(5), 2);
  ASSERT_EQ(tasks.size(), 3u);
  EXPECT_EQ(tasks[0].size(), 2u);
  EXPECT_EQ(tasks[2].size(), 1u);
  EXPECT_EQ(tasks[2][0].run_id, "run4");
  EXPECT_EQ(plan_tasks(runs(3), 1).size(), 3u);
  EXPECT_EQ(plan_tasks(runs(3), 10).size(), 1u);
  EXPECT_TRUE(plan_tasks({}, 2).empty());
}

TEST(Slurm, ScriptIsAnArrayBashAcceptsAndItsTaskReadsItsPoints) {
  const ScriptOptions o = options();
  const std::string script = job_script(o, plan_tasks(runs(5), 2));
  EXPECT_NE(script.find("#SBATCH --array=0-2\n"), std::string::npos);
  EXPECT_NE(script.find("#SBATCH --cpus-per-task=4\n"), std::string::npos);
  EXPECT_NE(script.find("#SBATCH --output=/data/main.db.shards/%A_%a.log\n"), std::string::npos);
  EXPECT_EQ(script.find("--partition"), std::string::npos);  // none given
  EXPECT_NE(script.find("'/data/it'\\''s a study.toml'"), std::string::npos);
  // Run the script's lines up to the command, as task 1 of job 77 would,
  // and print what the command would get.
  const auto dir = std::filesystem::temp_directory_path() /
                   ("fracmap_test_slurm." + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  // The shard starts as a copy of the numbering database, renamed whole.
  EXPECT_NE(script.find("if [[ ! -e \"$shard.db\" ]]; then\n  cp -- "
                        "'/data/main.db.shards/submit-1-9.points.db' \"$shard.db.part\" && "
                        "mv -- \"$shard.db.part\" \"$shard.db\""),
            std::string::npos);
  EXPECT_LT(script.find("cp -- "), script.find("'/opt/fracmap"));
  std::string head = script.substr(0, script.find("if [[ ! -e"));
  {
    std::ofstream f(dir / "head.sh");
    f << "SLURM_ARRAY_JOB_ID=77 SLURM_ARRAY_TASK_ID=1\n" << head
      << "printf '%s|%s' \"$shard\" \"${points[$SLURM_ARRAY_TASK_ID]}\" > out.txt\n";
  }
  ASSERT_EQ(std::system(("cd '" + dir.string() + "' && bash head.sh").c_str()), 0);
  std::ifstream in(dir / "out.txt");
  std::string got;
  std::getline(in, got);
  EXPECT_EQ(got, "/data/main.db.shards/77_1|4,6");
  std::filesystem::remove_all(dir);
}

TEST(Slurm, RecordedTaskHasItsFilesAndExactCommand) {
  const db::SubmittedTask t = task_record(options(), "123", 2, {{4, "a"}, {6, "b"}});
  EXPECT_EQ(t.shard, "/data/main.db.shards/123_2.db");
  EXPECT_EQ(t.log, "/data/main.db.shards/123_2.log");
  EXPECT_EQ(t.exit_file, "/data/main.db.shards/123_2.exit");
  EXPECT_EQ(t.command,
            "'/opt/fracmap/bin/fracmap' run '/data/it'\\''s a study.toml' --db "
            "'/data/main.db.shards/123_2'.db --points 4,6 --cache '/data/main.db.cache/specimens' "
            "-t 4 --max-wall 0 --no-report --fidelity 'paper'");
  ASSERT_EQ(t.runs.size(), 2u);
}

TEST(Slurm, ProgramOutputAndExitCodeAreCaptured) {
  const ProgramResult r = run_program({"sh", "-c", "echo out; echo err >&2; exit 3"});
  EXPECT_TRUE(r.started);
  EXPECT_EQ(r.exit_code, 3);
  EXPECT_EQ(r.out, "out\n");
  EXPECT_EQ(r.err, "err\n");
  const ProgramResult missing = run_program({"fracmap-no-such-program"});
  EXPECT_FALSE(missing.started);
  EXPECT_NE(missing.err.find("cannot run fracmap-no-such-program"), std::string::npos);
}

}  // namespace
}  // namespace fracmap::study::slurm
