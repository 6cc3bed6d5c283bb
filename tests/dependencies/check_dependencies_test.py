#!/usr/bin/env python3
"""scripts/check-dependencies.py passes on the tree and fails, naming file:line and the rule, on
violations planted in a copy of it (one per test)."""

import os
import re
import shutil
import subprocess
import sys
import tempfile
import unittest

SOURCE = os.environ.get("RECONPLAN_SOURCE_DIR") or os.path.dirname(os.path.dirname(os.path.dirname(
    os.path.abspath(__file__))))
CHECKER = os.path.join(SOURCE, "scripts", "check-dependencies.py")


def run_checker(root):
    result = subprocess.run([sys.executable, CHECKER, "--root", root], capture_output=True, text=True)
    return result.returncode, result.stdout


class CheckDependencies(unittest.TestCase):
    def setUp(self):
        self.tmp = tempfile.TemporaryDirectory(prefix="reconplan-deps-")
        self.root = os.path.join(self.tmp.name, "tree")
        ignore_top = shutil.ignore_patterns(".git", "build", "build-*", "*.pyc")
        shutil.copytree(SOURCE, self.root, ignore=ignore_top)

    def tearDown(self):
        self.tmp.cleanup()

    def write(self, path, text):
        full = os.path.join(self.root, path)
        os.makedirs(os.path.dirname(full), exist_ok=True)
        with open(full, "w", encoding="utf-8") as f:
            f.write(text)

    def append(self, path, text):
        with open(os.path.join(self.root, path), "a", encoding="utf-8") as f:
            f.write(text)

    def edit_doc(self, old, new):
        path = os.path.join(self.root, "docs", "architecture.md")
        with open(path, encoding="utf-8") as f:
            text = f.read()
        self.assertIn(old, text)
        with open(path, "w", encoding="utf-8") as f:
            f.write(text.replace(old, new, 1))

    def assert_fails_with(self, *patterns):
        code, out = run_checker(self.root)
        self.assertEqual(code, 1, out)
        for pattern in patterns:
            self.assertRegex(out, pattern)
        return out

    def test_the_tree_follows_the_rule(self):
        code, out = run_checker(SOURCE)
        self.assertEqual(code, 0, out)

    def test_the_copy_follows_the_rule(self):
        code, out = run_checker(self.root)
        self.assertEqual(code, 0, out)

    def test_a_module_including_one_above_it_fails_at_its_line(self):
        self.write("core/reconplan/geometry/planted.h",
                   '#pragma once\n// planted\n#include "reconplan/util/errors.h"\n#include <reconplan/engine/heuristic.h>\n')
        out = self.assert_fails_with(r"core/reconplan/geometry/planted\.h:4: `geometry` includes "
                                     r"`reconplan/engine/heuristic\.h` of the module `engine`, which is not below it")
        self.assertNotIn("planted.h:3", out)  # util is below geometry

    def assert_planted_include_fails(self, path, include, pattern):
        """Appends `#include "include"` to `path` and expects the checker to name it with `pattern`."""
        self.append(path, f'\n#include "{include}"\n')
        self.assert_fails_with(re.escape(path) + r":\d+: " + pattern)

    def test_the_core_including_an_upper_library_fails(self):
        self.assert_planted_include_fails("core/reconplan/engine/objective.h", "reconplan/pipeline/plan_engine.h",
                                          r"`engine` includes `reconplan/pipeline/plan_engine\.h` of the module `pipeline`")

    def test_a_plugin_including_an_upper_module_fails(self):
        self.assert_planted_include_fails("plugins/heuristics/smith2018/smith2018.cpp", "reconplan/pipeline/plan_engine.h",
                                          r"`plugins/<kind>/<name>` includes `reconplan/pipeline/plan_engine\.h`")

    def test_a_plugin_folder_outside_plugins_is_checked_too(self):
        self.assert_planted_include_fails("tests/example_plugins/pair_count/pair_count.cpp",
                                          "reconplan/pipeline/plan_engine.h",
                                          r"`plugins/<kind>/<name>` includes `reconplan/pipeline/plan_engine\.h`")

    def test_a_plugin_including_another_plugins_file_fails(self):
        self.assert_planted_include_fails("plugins/optimizers/simplex/simplex_optimizer.cpp",
                                          "../../backends/cpu/embree_scene.h",
                                          r"includes `plugins/backends/cpu/embree_scene\.h` of another plugin")

    def test_a_plugin_including_a_header_only_another_plugin_has_fails(self):
        self.assert_planted_include_fails("plugins/tour/two_opt/two_opt_tour.cpp", "observation_store.h",
                                          r"includes `observation_store\.h` of the plugin plugins/backends/cpu")

    def test_the_suite_including_a_plugins_file_fails(self):
        self.assert_planted_include_fails("tests/backends/backend_contract_test.cpp",
                                          "../../plugins/backends/cpu/embree_scene.h",
                                          r"the test suite includes `\.\./\.\./plugins/backends/cpu/embree_scene\.h` "
                                          r"of the plugin plugins/backends/cpu")

    def test_the_suite_including_a_header_only_a_plugin_has_fails(self):
        self.assert_planted_include_fails("tests/tour/two_opt_test.cpp", "observation_store.h",
                                          r"the test suite includes `observation_store\.h` of the plugin "
                                          r"plugins/backends/cpu")

    def test_a_bench_program_including_the_cli_fails(self):
        self.write("bench/planted/planted_bench.cpp",
                   '#include "reconplan/pipeline/plan_engine.h"\n#include "reconplan/cli/commands.h"\n')
        out = self.assert_fails_with(r"bench/planted/planted_bench\.cpp:2: `bench` includes `reconplan/cli/")
        self.assertNotIn("planted_bench.cpp:1", out)

    def test_a_new_module_without_a_row_fails(self):
        self.write("core/reconplan/newmodule/thing.h", "#pragma once\n")
        self.assert_fails_with(r"core/reconplan/newmodule: a module without a row")

    def test_a_row_naming_a_module_above_it_fails(self):
        self.edit_doc("| `geometry` | `reconplan_core` | `util` |", "| `geometry` | `reconplan_core` | `engine` |")
        self.assert_fails_with(r"docs/architecture\.md:\d+: `geometry` may include `engine`, which is not a row above it")

    def test_a_wrong_library_fails(self):
        self.edit_doc("| `trajectory` | `reconplan_trajectory` |", "| `trajectory` | `reconplan_core` |")
        self.assert_fails_with(r"the table says `trajectory` is in `reconplan_core`, core/CMakeLists\.txt builds it "
                               r"into `reconplan_trajectory`")

    def test_a_row_that_the_build_does_not_link_fails(self):
        self.edit_doc("| `trajectory` | `reconplan_trajectory` | `tour` `camera` |",
                      "| `trajectory` | `reconplan_trajectory` | `tour` `camera` `proxy` |")
        self.assert_fails_with(r"the table lets `trajectory` include `proxy` \(in `reconplan_proxy`\), but "
                               r"core/reconplan/trajectory/CMakeLists\.txt does not link `reconplan_proxy`")

    def test_a_cited_path_that_is_not_in_the_repository_fails(self):
        self.append("docs/architecture.md", "\nSee `engine/no_such_header.h` and `no_such_file.cpp`.\n")
        self.assert_fails_with(r"docs/architecture\.md:\d+: cites `engine/no_such_header\.h`, which is not in",
                               r"cites `no_such_file\.cpp`")

    def test_a_moved_file_is_followed_by_the_rule(self):
        # Moving a header between modules needs no edit of the checker: it follows the folders.
        os.makedirs(os.path.join(self.root, "core/reconplan/io"), exist_ok=True)
        shutil.move(os.path.join(self.root, "core/reconplan/geometry/types.h"),
                    os.path.join(self.root, "core/reconplan/io/types.h"))
        self.assert_planted_include_fails("core/reconplan/geometry/mesh.h", "reconplan/io/types.h",
                                          r"`geometry` includes `reconplan/io/types\.h` of the module `io`")

    def test_an_exception_that_excuses_nothing_fails(self):
        path = os.path.join(self.root, "plugins/heuristics/furukawa2010/furukawa2010_test.cpp")
        with open(path, encoding="utf-8") as f:
            text = f.read()
        with open(path, "w", encoding="utf-8") as f:
            f.write(re.sub(r'#include "\.\./smith2018/smith2018_math\.h"\n', "", text))
        self.assert_fails_with(r"the exception for `plugins/heuristics/furukawa2010/furukawa2010_test\.cpp` including "
                               r"`\.\./smith2018/smith2018_math\.h` excuses nothing")


if __name__ == "__main__":
    unittest.main()
