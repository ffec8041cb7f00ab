#!/usr/bin/python3
"""The one runner of the studies behind results/, each a manifest in
configs/experiments/ (checked and read through build/bin/irvic-experiment):

    tools/run_experiment.py table1 [--envs n3s4,...] [--methods irvic,...] [--seeds 10] [--jobs 2]
    tools/run_experiment.py table1 --report-only          # results/table1.md / .csv, results/curves/
    tools/run_experiment.py beta-sweep [--betas 0,1e-6,1e-4,1e-3,1e-2] [--seeds 3] [--kappa fixed|matched] [--report-only]
    tools/run_experiment.py pretraining [NAME...]         # the encoders and heatmaps (results/encoders/, results/heatmaps/)
    tools/run_experiment.py ablation [--rows all] [--env n6s25] [--method count] [--report-only] [--plot]
    tools/run_experiment.py comparison [NAME...] [--report-only]   # lag and data-parallel (results/comparisons/)
    tools/run_experiment.py option-seeds NAME [--seeds 141-160]    # the quick start over seeds (results/option_seeds/)
    tools/run_experiment.py option-seeds --report-only             # every option-seeds summary.md
    tools/run_experiment.py kappa [NAME...] [--report-only]        # a method's kappa on validation (results/kappa_selection/)

Each study's jobs are kept small in results/jobs/ (committed), so a job that
finished on any machine is not run again and --report-only regenerates a
study's tables and plots from them. `--manifest` reads another manifest
(default: the study's own). `tools/run_experiment.py STUDY --help` lists a
study's options. Exits non-zero with a message when a study cannot go on.
"""
import argparse
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from experiments import ablation, beta_sweep, comparison, kappa_selection, option_seeds, pretraining, table1  # noqa: E402
from experiments.common import StudyError  # noqa: E402

STUDIES = {
    "table1": (table1, "Table 1: every bonus on every transfer env over seeds (configs/experiments/paper.pbtxt)"),
    "beta-sweep": (beta_sweep, "IR-VIC on N6S25 with an N2S10 encoder per beta (paper.pbtxt's beta_sweep)"),
    "pretraining": (pretraining, "option discovery and InfoBot runs: the encoders and heatmaps (paper.pbtxt)"),
    "ablation": (ablation, "our transfer setup against the authors' (configs/experiments/ablation.pbtxt)"),
    "comparison": (comparison, "policy lag and data-parallel learners (configs/experiments/comparisons.pbtxt)"),
    "option-seeds": (option_seeds, "the quick start over seeds (configs/experiments/option_seeds.pbtxt)"),
    "kappa": (kappa_selection, "a transfer method's kappa chosen on validation, on tuning seeds (paper.pbtxt)"),
}


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    sub = p.add_subparsers(dest="study", required=True, metavar="STUDY")
    for name, (module, help_text) in STUDIES.items():
        s = sub.add_parser(name, help=help_text, description=help_text)
        s.add_argument("--manifest", default=None, help="another manifest (default: the study's own)")
        module.add_arguments(s)
    a = p.parse_args()
    a.command = "tools/run_experiment.py " + " ".join(sys.argv[1:])
    try:
        STUDIES[a.study][0].main(a)
    except StudyError as e:
        sys.exit(f"run_experiment.py {a.study}: {e}")


if __name__ == "__main__":
    main()
