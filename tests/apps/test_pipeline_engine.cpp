// The pipeline engine (apps/pipeline/step_graph.hpp) on a small graph of toy
// steps whose runs are counted: cache hits, exactly-the-dependents reruns,
// --force, failures that keep earlier results and name the input to fix.
//
//   a (reads a.txt) -> b (reads b.txt, after a) -> c (after a and b)
//   d (reads d.txt, independent)
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <map>

#include "apps/pipeline/step_graph.hpp"
#include "core/atomic_file.hpp"
#include "core/error.hpp"
#include "tests/support/cli_run.hpp"

namespace fs = std::filesystem;
using namespace bodytwin;
using namespace bodytwin::pipeline;

namespace {

struct Toy {
  std::string dir;
  std::map<std::string, int> runs;
  std::string fail_in;  // a step that throws an InputError naming its input

  void put(const std::string& name, const std::string& text) { std::ofstream(dir + "/" + name) << text; }

  Step file_step(const std::string& name, const std::vector<std::string>& after, const std::string& input) {
    Step s;
    s.name = name;
    s.title = "toy " + name;
    s.after = after;
    s.declare = [input](const SubjectFile& subj) {
      StepInputs in;
      if (!input.empty()) in.files.push_back({"inputs." + input, subj.input_path("inputs." + input)});
      in.settings = {{"gain", subj.node("gain").as<double>(1.0)}};
      return in;
    };
    s.run = [this, name, after, input](StepContext& ctx) {
      ++runs[name];
      if (fail_in == name) throw ParseError(ctx.input("inputs." + input), "line 1: not a number");
      std::string text = name + ":";
      if (!input.empty()) text += read_file(ctx.input("inputs." + input));
      for (const auto& a : after) text += "|" + read_file(ctx.upstream(a, "out.txt"));
      ctx.write("out.txt", text);
    };
    return s;
  }

  std::vector<Step> steps() {
    return {file_step("a", {}, "a"), file_step("b", {"a"}, "b"), file_step("c", {"a", "b"}, ""),
            file_step("d", {}, "d")};
  }

  RunSummary run(bool force = false) {
    RunOptions o;
    o.out_dir = dir + "/out";
    o.force = force;
    o.progress = false;
    o.version = "test";
    return run_steps(steps(), subject(), o);
  }

  // A subject file of toy keys (the engine reads steps' keys only through
  // SubjectFile::node/input_path, so the calib schema is not needed here).
  SubjectFile subject() const {
    SubjectFile s;
    s.path = dir + "/subject.yaml";
    s.dir = dir;
    s.root = YAML::LoadFile(s.path);
    s.id = "toy";
    return s;
  }

  explicit Toy(const std::string& name) : dir(bodytwin::testing::scratch_dir(name)) {
    put("subject.yaml", "gain: 2\ninputs: {a: a.txt, b: b.txt, d: d.txt}\n");
    put("a.txt", "A");
    put("b.txt", "B");
    put("d.txt", "D");
  }
};

std::vector<std::string> statuses(const RunSummary& s) {
  std::vector<std::string> out;
  for (const auto& r : s.steps) out.push_back(to_string(r.status));
  return out;
}

using V = std::vector<std::string>;

}  // namespace

TEST(PipelineEngine, FirstRunRunsAllSecondRunIsCached) {
  Toy t("engine_cache");
  const auto s1 = t.run();
  ASSERT_TRUE(s1.success) << s1.message;
  EXPECT_EQ(statuses(s1), (V{"ran", "ran", "ran", "ran"}));
  EXPECT_EQ(read_file(t.dir + "/out/c/out.txt"), "c:|a:A|b:B|a:A");
  const auto s2 = t.run();
  EXPECT_EQ(statuses(s2), (V{"cached", "cached", "cached", "cached"}));
  EXPECT_EQ(t.runs["a"], 1);
  EXPECT_EQ(t.runs["d"], 1);
  const auto m = nlohmann::json::parse(read_file(t.dir + "/out/manifest.json"));
  EXPECT_EQ(m["steps"]["b"]["status"], "ok");
  EXPECT_EQ(m["steps"]["b"]["inputs"][0]["key"], "inputs.b");
  EXPECT_EQ(m["steps"]["b"]["upstream"].size(), 1u);
  EXPECT_EQ(m["steps"]["c"]["key"], s1.find("c")->key);
}

TEST(PipelineEngine, ChangingOneInputRerunsExactlyItsDependents) {
  Toy t("engine_dependents");
  ASSERT_TRUE(t.run().success);
  t.put("b.txt", "B2");
  EXPECT_EQ(statuses(t.run()), (V{"cached", "ran", "ran", "cached"}));
  EXPECT_EQ(read_file(t.dir + "/out/c/out.txt"), "c:|a:A|b:B2|a:A");
  t.put("d.txt", "D2");
  EXPECT_EQ(statuses(t.run()), (V{"cached", "cached", "cached", "ran"}));
  t.put("a.txt", "A2");
  EXPECT_EQ(statuses(t.run()), (V{"ran", "ran", "ran", "cached"}));
}

TEST(PipelineEngine, ChangingASettingRerunsTheStepsThatReadIt) {
  Toy t("engine_settings");
  ASSERT_TRUE(t.run().success);
  t.put("subject.yaml", "gain: 3\ninputs: {a: a.txt, b: b.txt, d: d.txt}\n");
  // Every toy step reads `gain`; the outputs do not depend on it, so the
  // settings (not upstream outputs) must be what triggers each rerun.
  EXPECT_EQ(statuses(t.run()), (V{"ran", "ran", "ran", "ran"}));
}

TEST(PipelineEngine, ForceRerunsEverything) {
  Toy t("engine_force");
  ASSERT_TRUE(t.run().success);
  EXPECT_EQ(statuses(t.run(true)), (V{"ran", "ran", "ran", "ran"}));
  EXPECT_EQ(t.runs["c"], 2);
}

TEST(PipelineEngine, MissingOrEditedOutputsAreRebuilt) {
  Toy t("engine_outputs");
  ASSERT_TRUE(t.run().success);
  fs::remove_all(t.dir + "/out/d");
  std::ofstream(t.dir + "/out/a/out.txt") << "tampered";
  const auto s = t.run();
  EXPECT_EQ(statuses(s), (V{"ran", "cached", "cached", "ran"}));
  EXPECT_EQ(read_file(t.dir + "/out/a/out.txt"), "a:A");
}

TEST(PipelineEngine, FailingStepKeepsEarlierResultsAndNamesTheInput) {
  Toy t("engine_fail");
  ASSERT_TRUE(t.run().success);
  const std::string a_before = read_file(t.dir + "/out/a/out.txt");
  const std::string b_before = read_file(t.dir + "/out/b/out.txt");
  t.put("a.txt", "A2");
  t.fail_in = "b";
  const auto s = t.run();
  EXPECT_FALSE(s.success);
  EXPECT_EQ(statuses(s), (V{"ran", "failed", "not-run", "not-run"}));
  EXPECT_NE(s.message.find("step b failed"), std::string::npos) << s.message;
  EXPECT_NE(s.message.find("fix input inputs.b (" + t.dir + "/b.txt)"), std::string::npos) << s.message;
  EXPECT_EQ(s.message.find('\n'), std::string::npos);
  EXPECT_NE(read_file(t.dir + "/out/a/out.txt"), a_before);  // a ran with the new input
  EXPECT_EQ(read_file(t.dir + "/out/b/out.txt"), b_before);  // b's previous outputs are intact
  EXPECT_FALSE(fs::exists(t.dir + "/out/.b.partial"));
  const auto m = nlohmann::json::parse(read_file(t.dir + "/out/manifest.json"));
  EXPECT_EQ(m["steps"]["b"]["status"], "failed");
  // Fixed: b and its dependents run, a stays cached.
  t.fail_in.clear();
  EXPECT_EQ(statuses(t.run()), (V{"cached", "ran", "ran", "cached"}));
}

TEST(PipelineEngine, MissingInputFileIsAFailureNamingTheKey) {
  Toy t("engine_missing");
  fs::remove(t.dir + "/d.txt");
  const auto s = t.run();
  EXPECT_FALSE(s.success);
  EXPECT_EQ(s.find("d")->status, StepStatus::Failed);
  EXPECT_NE(s.message.find("inputs.d"), std::string::npos) << s.message;
  EXPECT_NE(s.message.find("does not exist"), std::string::npos) << s.message;
}

TEST(PipelineEngine, CopiedSubjectFolderStaysCached) {
  Toy t("engine_copy");
  ASSERT_TRUE(t.run().success);
  const std::string copy = t.dir + "_moved";
  fs::remove_all(copy);
  fs::copy(t.dir, copy, fs::copy_options::recursive);
  t.dir = copy;
  EXPECT_EQ(statuses(t.run()), (V{"cached", "cached", "cached", "cached"}));
}

TEST(PipelineEngine, MalformedStepListIsAProgrammingError) {
  Toy t("engine_bad_list");
  auto steps = t.steps();
  std::swap(steps[0], steps[1]);  // b before a
  RunOptions o;
  o.out_dir = t.dir + "/out";
  o.progress = false;
  EXPECT_THROW(run_steps(steps, t.subject(), o), std::logic_error);
}

// A second run on a folder that a run is writing refuses in one line, before
// it reads the manifest or writes anything; the first run finishes whole.
// (The second run starts from inside a step of the first, so the overlap is
// certain, not a race the test might miss.)
TEST(PipelineEngine, ASecondRunOnAFolderInUseRefusesAndTheFirstFinishes) {
  Toy t("engine_lock");
  std::string refusal;
  auto steps = t.steps();
  const auto run_d = steps[3].run;
  steps[3].run = [&](StepContext& ctx) {
    try {
      t.run();
    } catch (const InputError& e) {
      refusal = e.what();
    }
    run_d(ctx);
  };
  RunOptions o;
  o.out_dir = t.dir + "/out";
  o.progress = false;
  o.version = "test";
  const auto s = run_steps(steps, t.subject(), o);
  ASSERT_TRUE(s.success) << s.message;
  EXPECT_EQ(statuses(s), (V{"ran", "ran", "ran", "ran"}));
  EXPECT_NE(refusal.find(o.out_dir + ": another bodytwin run is writing this output folder; "), std::string::npos)
      << refusal;
  EXPECT_NE(refusal.find("give another output folder"), std::string::npos) << refusal;
  EXPECT_EQ(refusal.find('\n'), std::string::npos);
  EXPECT_EQ(t.runs["a"], 1);  // the refused run ran nothing
  // The lock file left behind by a finished (or killed) run does not block the next one.
  ASSERT_TRUE(fs::exists(o.out_dir + "/.bodytwin.lock"));
  EXPECT_EQ(statuses(t.run()), (V{"cached", "cached", "cached", "cached"}));
}
