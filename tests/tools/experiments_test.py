#!/usr/bin/python3
"""The study runner's arithmetic: the Clopper-Pearson interval of a rate over
seeds, a curriculum's path from metrics rows, an ablation row's settings, a
comparison's summary of a learning curve, Table 1's fixed statistics (t
intervals, Welch, Holm), a transfer job's record of its resumes, which
kept runs the pretraining report draws and the beta sweep's kappa chosen on
validation."""
import json
import math
import os
import sys
import tempfile
import unittest

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "tools"))
from experiments import (beta_sweep, comparison, jobs, kappa_selection, option_seeds, pretraining, significance,  # noqa: E402
                         table1, transfer)
from experiments.ablation import Ablation  # noqa: E402


class ClopperPearson(unittest.TestCase):
    def test_intervals_are_the_beta_quantiles(self):
        # scipy.stats.beta.ppf of the bounds
        for (k, n), (low, high) in {(19, 20): (0.75127, 0.99873), (10, 20): (0.27196, 0.72804),
                                    (0, 5): (0.0, 0.52182), (5, 5): (0.47818, 1.0), (1, 5): (0.00505, 0.71642)}.items():
            got = option_seeds.clopper_pearson(k, n)
            self.assertAlmostEqual(got[0], low, places=4, msg=f"{k} of {n}")
            self.assertAlmostEqual(got[1], high, places=4, msg=f"{k} of {n}")

    def test_rate_lines_keep_cpus_apart(self):
        rows = [{"cpu": "A", "in_range": "yes", "training_s": "250", "commit": "c1"},
                {"cpu": "A", "in_range": "no", "training_s": "270", "commit": "c1"},
                {"cpu": "B", "in_range": "yes", "training_s": "", "commit": "c1"}]
        lines = option_seeds.rate_lines(rows)
        self.assertEqual(len(lines), 2)
        self.assertIn("A: 1 of 2 in range", lines[0])
        self.assertIn("median training 260 s", lines[0])
        self.assertIn("B: 1 of 1 in range", lines[1])


class SeedClaims(unittest.TestCase):
    def test_a_live_claim_holds_and_a_dead_ones_is_taken_over(self):
        option_seeds.RUNS = tempfile.mkdtemp()
        first = option_seeds.claim_seed("study", 7)
        self.assertIsNotNone(first)
        self.assertIsNone(option_seeds.claim_seed("study", 7), "this process holds it")
        with open(first, "w") as f:
            f.write("999999999\n")  # no such process
        self.assertIsNotNone(option_seeds.claim_seed("study", 7))


class CurriculumPath(unittest.TestCase):
    def test_growths_moves_and_restarts(self):
        rows = [{"K": 2, "version": 100, "options_reached": 2, "option_moved": None, "option_restarts": 0},
                {"K": 4, "version": 200, "options_reached": 2, "option_moved": None, "option_restarts": 0},
                {"K": 4, "version": 300, "options_reached": 3, "option_moved": 1, "option_restarts": 1},
                {"K": 2, "version": 400, "options_reached": 2, "option_moved": float("nan"), "option_restarts": 1}]
        growths, moves, restarts, last = option_seeds.curriculum_path(rows)
        self.assertEqual(growths, [(2, 4, 200, 2), (4, 2, 400, 3)])
        self.assertEqual(moves, {4: 1})
        self.assertEqual(restarts, 1)
        self.assertEqual(last["version"], 400)


class AblationRows(unittest.TestCase):
    def ablation(self):
        class T:
            manifest_path = "m"
            manifest = {"ablation": {"env": "a", "method": "count", "seeds": 3, "difference": [
                {"key": "D1", "what": "w1", "ours_what": "o1", "ours": [{"set": ["x=0"]}], "theirs": [{"set": ["x=1"]}]},
                {"key": "D2", "what": "w2", "ours_what": "o2",
                 "ours": [{"set": ["y=0"]}, {"env": "b", "set": ["y=5"]}], "theirs": [{"set": ["y=1"]}]}]}}
        return Ablation(T())

    def test_rows_take_the_differences_in_order(self):
        rows = self.ablation().rows()
        self.assertEqual(rows["upto-D1"][1], {"D1"})
        self.assertEqual(rows["upto-D2"][1], {"D1", "D2"})
        self.assertEqual(rows["authors-minus-D1"][1], {"D2"})
        self.assertIn("o1", rows["authors-minus-D1"][0])

    def test_an_env_entry_replaces_the_general_one(self):
        a = self.ablation()
        self.assertEqual(a.settings("a", set()), ["x=0", "y=0"])
        self.assertEqual(a.settings("b", set()), ["x=0", "y=5"])
        self.assertEqual(a.settings("b", {"D1", "D2"}), ["x=1", "y=1"])


class ComparisonSummary(unittest.TestCase):
    def test_held_at_last_fifth_and_second_half_minimum(self):
        d = tempfile.mkdtemp()
        n = 200
        success = [0.0] * 50 + [1.0] * 100 + [0.5] * 50  # solved, then half lost
        with open(os.path.join(d, "metrics.jsonl"), "w") as f:
            for i, s in enumerate(success):
                f.write(f'{{"version": {i + 1}, "env_steps": {1000 * (i + 1)}, "success_rate": {s}, '
                        f'"policy_lag": 0, "elapsed_s": {i}}}\n')
        s = comparison.summarize(d, "success_rate")
        # the first 50-update window with 48 of 50 at 1.0 ends at update 98
        self.assertEqual(s["held_0.95_at"], 1000 * 98)
        self.assertAlmostEqual(s["last_20pct_mean"], 0.5 * 40 / 40)
        self.assertAlmostEqual(s["second_half_min"], 0.5)
        self.assertEqual(s["elapsed_s"], n - 1)


class Significance(unittest.TestCase):
    # The references are R's: pt, qt, pbeta, t.test(var.equal = FALSE), p.adjust(method = "holm").
    def test_t_distribution_and_incomplete_beta(self):
        self.assertAlmostEqual(significance.t_two_sided_p(2.0, 10), 0.07338803, places=7)
        self.assertAlmostEqual(significance.t_quantile(0.975, 9), 2.262157, places=5)
        self.assertAlmostEqual(significance.t_quantile(0.975, 1), 12.706205, places=5)
        self.assertAlmostEqual(significance.regularized_beta(2, 3, 0.4), 0.5248, places=10)

    def test_welch_and_the_mean_interval(self):
        t, df, p = significance.welch([1, 2, 3, 4, 5], [2, 4, 6, 8, 10])
        self.assertAlmostEqual(t, -1.897367, places=5)
        self.assertAlmostEqual(df, 5.882353, places=5)
        self.assertAlmostEqual(p, 0.1075312, places=6)
        m, se, low, high = significance.mean_interval([1, 2, 3, 4, 5])
        self.assertEqual(m, 3)
        self.assertAlmostEqual(low, 1.036757, places=5)
        self.assertAlmostEqual(high, 4.963243, places=5)

    def test_holm_is_step_down_and_monotone(self):
        adjusted = significance.holm([0.01, 0.04, 0.03, float("nan")])
        self.assertEqual([round(x, 10) for x in adjusted[:3]], [0.03, 0.06, 0.06])
        self.assertTrue(adjusted[3] != adjusted[3], "nan stays out of the family")
        self.assertEqual(significance.holm([0.5, 0.6]), [1.0, 1.0], "capped at 1")


class KappaChoice(unittest.TestCase):
    def test_the_highest_mean_wins_ties_go_to_the_smaller_kappa_unfinished_ones_do_not_compete(self):
        nan = float("nan")
        self.assertEqual(kappa_selection.choose({0.01: 0.5, 0.03: 0.7, 0.1: 0.6}), 0.03)
        self.assertEqual(kappa_selection.choose({0.1: 0.7, 0.03: 0.7}), 0.03)
        self.assertEqual(kappa_selection.choose({0.01: nan, 0.03: 0.2}), 0.03)
        self.assertIsNone(kappa_selection.choose({0.01: nan}))


class HeldOutLayouts(unittest.TestCase):
    def test_seeds_follow_the_commit_and_miss_every_split(self):
        first, last = transfer.held_out_seeds("ffffffffff" + "0" * 30, 256)
        self.assertEqual(last - first, 255)
        self.assertGreaterEqual(transfer.held_out_seeds("0" * 40, 256)[0], 3 << 40, "past train, validation, test")
        self.assertLess(last, 4 << 40)
        self.assertNotEqual(transfer.held_out_seeds("1234567890abc", 4), transfer.held_out_seeds("1234567891abc", 4))


class JobRecords(unittest.TestCase):
    def job(self, rows, files=()):
        d = tempfile.mkdtemp()
        with open(os.path.join(d, "evaluation.csv"), "w") as f:
            f.write("env_steps,version,split,parameters,episodes,success_rate,average_return\n")
            for steps, success in rows:
                f.write(f"{steps},1,validation,current,256,{success},0\n")
        for name, text in files:
            with open(os.path.join(d, name), "w") as f:
                f.write(text)
        return d

    def test_a_step_validated_twice_counts_once_the_resumed_runs(self):
        d = self.job([(100, 0.1), (200, 0.2), (300, 0.3), (200, 0.25), (300, 0.35), (400, 0.4)])
        self.assertEqual(jobs.validation_successes(d), [(100, 0.1), (200, 0.25), (300, 0.35), (400, 0.4)])
        self.assertEqual(jobs.resumes(d), "200;300 validated twice")

    def test_resumes_come_from_the_record_or_are_none(self):
        recorded = self.job([(100, 0.1)], [("resumes.jsonl", '{"version": 3, "env_steps": 960}\n'
                                                              '{"version": 9, "env_steps": 2880}\n'), ("commit", "abc\n")])
        self.assertEqual(jobs.resumes(recorded), "960;2880")
        self.assertEqual(jobs.resumes(self.job([(100, 0.1)], [("commit", "abc\n")])), "none")
        self.assertEqual(jobs.resumes(self.job([(100, 0.1)])), "not recorded")

    def test_a_job_resumed_under_another_commit_keeps_both(self):
        d = self.job([])
        jobs.record(d, "commit", "abc")
        jobs.record(d, "commit", "abc")
        jobs.record(d, "commit", "def")
        self.assertEqual(jobs.job_commit(d), "abc;def")


class PretrainingReport(unittest.TestCase):
    def test_every_kept_map_is_drawn_a_listed_run_once_a_run_without_a_map_not(self):
        archive = tempfile.mkdtemp()
        for name, files in (("listed", ("done.json", "metrics.jsonl.xz", "heatmap.json")),
                            ("sweep-encoder", ("done.json", "heatmap.json")), ("infobot", ("done.json",))):
            os.makedirs(os.path.join(archive, name))
            for f in files:
                open(os.path.join(archive, name, f), "w").close()
        drawn = []
        saved = (pretraining.ARCHIVE, pretraining.RUNS, pretraining.draw_heatmap)
        pretraining.ARCHIVE, pretraining.RUNS = archive, tempfile.mkdtemp()
        pretraining.draw_heatmap = lambda d, name: drawn.append((os.path.basename(d), name))
        try:
            report = pretraining.Pretraining.__new__(pretraining.Pretraining)
            report.names, report.figures = ["listed", "never-trained"], []
            report.report()
        finally:
            pretraining.ARCHIVE, pretraining.RUNS, pretraining.draw_heatmap = saved
        self.assertEqual(drawn, [("listed", "listed"), ("sweep-encoder", "sweep-encoder")])


class EncoderRun(unittest.TestCase):
    def test_the_archived_encoder_serves_even_when_the_config_was_trained_again(self):
        runs, archive = tempfile.mkdtemp(), tempfile.mkdtemp()
        for top, names in ((runs, ("retrained", "only-trained")), (archive, ("retrained",))):
            for name in names:
                os.makedirs(os.path.join(top, name, "artifact"))
                for f in ("done.json", os.path.join("artifact", "artifact.json")):
                    open(os.path.join(top, name, f), "w").close()
        saved = (pretraining.RUNS, pretraining.ENCODER_ARCHIVE)
        pretraining.RUNS, pretraining.ENCODER_ARCHIVE = runs, archive
        try:
            p = pretraining.Pretraining.__new__(pretraining.Pretraining)
            self.assertEqual(p.encoder_run("retrained"), os.path.join(archive, "retrained"))
            self.assertEqual(p.encoder_run("only-trained"), os.path.join(runs, "only-trained"))
            self.assertIsNone(p.encoder_run("never-trained"))
        finally:
            pretraining.RUNS, pretraining.ENCODER_ARCHIVE = saved


class BetaSweepKappaOnValidation(unittest.TestCase):
    def sweep(self):
        sweep = beta_sweep.Sweep.__new__(beta_sweep.Sweep)
        sweep.spec, sweep.env, sweep.kappa_rule = {"kappa_factor": [0.3, 1, 3], "kappa_seed": [11, 12]}, "n6s25", "validated"
        sweep.run_root = tempfile.mkdtemp()
        sweep.candidates = lambda beta: [0.1, 0.3, 1.0]
        return sweep

    def finish(self, sweep, kappa, seed, successes):
        d = sweep.selection_dir(sweep.run_root, "1e-3", kappa, seed)
        os.makedirs(d)
        with open(os.path.join(d, "evaluation.csv"), "w") as f:
            f.write("env_steps,version,split,parameters,episodes,success_rate,average_return\n")
            for i, success in enumerate(successes):
                f.write(f"{100 * (i + 1)},1,validation,current,256,{success},0\n")
        with open(os.path.join(d, "done.json"), "w") as f:
            f.write("{}\n")

    def test_the_best_mean_over_training_wins_once_every_job_has_finished(self):
        sweep = self.sweep()
        for seed in (11, 12):
            self.finish(sweep, 0.1, seed, [0.0, 0.2])    # mean 0.1
            self.finish(sweep, 0.3, seed, [0.1, 0.5])    # mean 0.3
        self.finish(sweep, 1.0, 11, [0.9, 0.9])
        with self.assertRaisesRegex(Exception, "not chosen yet"):
            sweep.kappa("1e-3")
        self.finish(sweep, 1.0, 12, [0.0, 0.0])          # mean over seeds 0.45
        self.assertEqual(sweep.kappa("1e-3"), 1.0)
        self.assertAlmostEqual(sweep.selection(sweep.run_root, "1e-3")[0.3], 0.3)
        known, _ = beta_sweep.runs_known(sweep, sweep.run_root, os.path.join(sweep.run_root, "none.csv"))
        self.assertEqual(known, {"1e-3"}, "the selections name the betas of a validated sweep")

    def test_a_tie_goes_to_the_smaller_kappa(self):
        sweep = self.sweep()
        for kappa in (0.1, 0.3, 1.0):
            for seed in (11, 12):
                self.finish(sweep, kappa, seed, [0.0 if kappa == 0.1 else 0.4])
        self.assertEqual(sweep.kappa("1e-3"), 0.3)


class Table1Tests(unittest.TestCase):
    def test_a_supplementary_row_is_tabulated_but_outside_the_tests_family(self):
        from types import SimpleNamespace
        spec = {"statistics": {"env": "n6s25", "method": "ref", "alpha": 0.05, "level": 0.95}}
        t = SimpleNamespace(manifest=spec, labels={"ref": "Ref", "other": "Other", "extra": "Extra"},
                            supplementary={"extra"})
        rows = [{"env": "n6s25", "method": m, "seed": s, "cpu": "c", "best_validation_test_success": v,
                 "validation_success_mean": v} for m, base in (("ref", 0.9), ("other", 0.5), ("extra", 0.7))
                for s, v in ((1, base), (2, base + 0.02), (3, base - 0.01))]
        text = "\n".join(table1.statistics_lines(t, rows, ["n6s25"], ["ref", "other", "extra"]))
        self.assertIn("| Extra | 70.3 ± 0.9", text, "its cell has an interval")
        self.assertIn("Holm's correction over the 1 pairs", text)
        self.assertNotIn("| Extra | 90", text, "no test against it")

    def test_the_confirmatory_part_comes_first_and_each_row_says_its_part(self):
        from types import SimpleNamespace
        t = SimpleNamespace(manifest={}, labels={"count": "count-based"}, supplementary=set(), paper={})
        def row(seed, success):
            return {"env": "n3s4", "method": "count", "seed": seed, "env_steps": 1, "final_test_success": success,
                    "final_test_return": 0, "best_validation_version": 1, "best_validation_test_success": success,
                    "best_validation_test_return": 0, "final_test_rooms_reached": 3,
                    "running_best_validation_success": success, "validations_after_solving": 0,
                    "dips_after_solving": 0, "learner_elapsed_s": 1, "wall_s": 2.0, "cpu": "c", "best_rule": "r",
                    "validation_success_mean": success, "commit": "abc", "resumes": "none",
                    "held_out_test_success": math.nan, "freeze_commit": ""}
        results = tempfile.mkdtemp()
        table1.write_tables(t, [("Confirmatory: seeds 201-202", "after the freeze", [row(201, 0.5), row(202, 0.7)]),
                                ("Exploratory: seeds 1-2", "tuned on", [row(1, 1.0), row(2, 1.0)])],
                            ["n3s4"], ["count"], results, "cmd")
        with open(os.path.join(results, "table1.md")) as f:
            md = f.read()
        self.assertLess(md.index("## Confirmatory"), md.index("## Exploratory"))
        self.assertIn("| count-based | 60.0 ± 10.0 (n=2) [n/a] |", md.split("## Exploratory")[0])
        with open(os.path.join(results, "table1.csv")) as f:
            self.assertEqual([line.rsplit(",", 1)[1].strip() for line in f][1:],
                             ["Confirmatory: seeds 201-202"] * 2 + ["Exploratory: seeds 1-2"] * 2)

    def test_a_cells_interval_stays_within_what_a_rate_can_be(self):
        self.assertEqual(table1.interval_cell([100.0, 100.0, 60.0], 0.95), "86.7 ± 13.3 [29.3, 100.0] (n=3)")
        self.assertEqual(table1.interval_cell([0.0, 0.0, 3.0], 0.95), "1.0 ± 1.0 [0.0, 5.3] (n=3)")
        self.assertEqual(table1.interval_cell([100.0] * 4, 0.95), "100.0 on all 4 seeds")

    def test_a_confirmatory_run_goes_on_only_under_the_freeze_it_started_under(self):
        freezes = ["a" * 40, ""]
        table1.check_one_freeze(freezes, "a" * 40)
        table1.check_one_freeze([], "b" * 40)
        with self.assertRaisesRegex(Exception, "started under the manifest of aaaaaaaaaa"):
            table1.check_one_freeze(freezes, "b" * 40)

    def test_the_freezes_are_read_from_finished_jobs_held_out_scores_only(self):
        root = tempfile.mkdtemp()
        for seed, freeze, done in ((201, "a" * 40, True), (202, "b" * 40, False)):
            d = table1.job_dir(root, "n6s25", "irvic", seed)
            os.makedirs(d)
            with open(jobs.rundir.path(d, "held_out_json"), "w") as f:
                json.dump({"success_rate": 0.9, "freeze_commit": freeze}, f)
            if done:
                open(jobs.rundir.path(d, "done"), "w").close()
        self.assertEqual(table1.scored_freezes(root, ["n6s25"], ["irvic"], [201, 202, 203]), ["a" * 40])

    def test_a_figures_seeds_are_named_as_a_range_when_consecutive(self):
        self.assertEqual(table1.seeds_text(range(201, 211)), "201-210")
        self.assertEqual(table1.seeds_text([1, 3, 5]), "1, 3, 5")
        self.assertEqual(table1.seeds_text([2, 1]), "1, 2")


class ArchiveTests(unittest.TestCase):
    def test_the_done_marker_is_archived_last(self):
        copied = []
        real_copy, real_archive_dir = jobs.shutil.copyfile, jobs.archive_dir
        jobs.shutil.copyfile = lambda src, dst: copied.append(os.path.basename(dst))
        jobs.archive_dir = lambda d: tempfile.mkdtemp()
        d = tempfile.mkdtemp()
        for name in ("done", "wall_s", "cpu"):
            open(jobs.rundir.path(d, name), "w").close()
        try:
            jobs.archive(d, ("done", "wall_s", "cpu"))
        finally:
            jobs.shutil.copyfile, jobs.archive_dir = real_copy, real_archive_dir
        self.assertEqual(copied[-1], os.path.basename(jobs.rundir.path(d, "done")))
        self.assertEqual(len(copied), 3)


class WallTimeTests(unittest.TestCase):
    def test_a_resumed_jobs_wall_time_adds_the_killed_segments(self):
        d = tempfile.mkdtemp()
        with open(jobs.rundir.path(d, "wall_so_far_s"), "w") as f:
            f.write("100.0\n")  # a segment killed after 100 s
        wall = jobs.run_timed(d, ["sleep", "0.3"], every_s=0.1)
        self.assertGreaterEqual(wall, 100.3)
        self.assertLess(wall, 110)
        with open(jobs.rundir.path(d, "wall_so_far_s")) as f:
            self.assertAlmostEqual(float(f.read()), wall, places=1)

    def test_a_failed_command_is_an_error_naming_its_log(self):
        with self.assertRaisesRegex(Exception, "exit 3.*launch.log"):
            jobs.run_timed(tempfile.mkdtemp(), ["sh", "-c", "exit 3"])


class RunAllTests(unittest.TestCase):
    def test_a_failed_job_lets_the_others_finish_then_fails_the_study(self):
        from experiments.common import StudyError, run_all
        ran = []
        def ok(name):
            return lambda: ran.append(name) or (tempfile.mkdtemp(), "ran", 1.0)
        def broken():
            raise StudyError("runs/x failed (exit 1)")
        with self.assertRaisesRegex(StudyError, r"1 of 3 jobs failed .*\n  runs/x failed"):
            run_all([(10, ok("a")), (10, broken), (10, ok("b"))], 1)
        self.assertEqual(sorted(ran), ["a", "b"])


class EtaTests(unittest.TestCase):
    def test_a_budget_that_ran_takes_its_own_time_an_unseen_one_goes_by_steps(self):
        from experiments.common import eta_seconds
        walls = {500: [30.0, 34.0]}
        self.assertEqual(eta_seconds([500, 500], walls, 2), 32.0)
        self.assertEqual(eta_seconds([10000], walls, 2), 10000 * 64.0 / 1000)  # one job left: alone
        walls[10000] = [290.0]
        self.assertEqual(eta_seconds([10000, 10000, 500], walls, 2), (290.0 * 2 + 32.0) / 2)
        self.assertIsNone(eta_seconds([], walls, 2))
        self.assertIsNone(eta_seconds([500], {}, 2))


class TransferJobTests(unittest.TestCase):
    def test_a_job_chosen_on_validation_keeps_no_parameters_and_scores_no_held_out_layouts(self):
        t = object.__new__(transfer.Transfer)
        t.manifest_path = "uncommitted.pbtxt"  # a held-out score would need it committed
        t.envs = {"n6s25": ("configs/transfer/multiroom_n6s25.pbtxt", 100, 10)}
        t.held_out, t.test_curve = {"n6s25": 256}, {"n6s25": True}
        t.methods, t.encoders = {"count": ("COUNT", {"n6s25": 0.1})}, {}
        launched = []
        real_launch = transfer.jobs.launch
        transfer.jobs.launch = lambda d, command: launched.append(command) or (d, "ran", 0.0)
        try:
            _, run = t.job(tempfile.mkdtemp(), "n6s25", "count", 11, 1.0, [], scored=False)
            run()
        finally:
            transfer.jobs.launch = real_launch
        self.assertNotIn("evaluation.keep_validated_parameters=true", launched[0])
        with self.assertRaisesRegex(Exception, "uncommitted.pbtxt"):
            t.job(tempfile.mkdtemp(), "n6s25", "count", 11, 1.0, [])  # scored: needs the freeze commit


if __name__ == "__main__":
    unittest.main()
