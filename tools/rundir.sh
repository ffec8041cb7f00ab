# The scripts' access to a run directory's files (sourced): tools/rundir.py's table.
#   run_file DIR NAME    # e.g. run_file runs/x metrics_csv -> runs/x/metrics.csv
#   run_finished DIR     # status 0 when the run reached its step budget (done.json)
#   run_rank DIR R       # rank R's run dir in a data-parallel run's dir
run_file() { /usr/bin/python3 "${IRVIC_TOOLS:-$(dirname "${BASH_SOURCE[0]}")}/rundir.py" path "$1" "$2"; }
run_finished() { /usr/bin/python3 "${IRVIC_TOOLS:-$(dirname "${BASH_SOURCE[0]}")}/rundir.py" finished "$1"; }
run_rank() { /usr/bin/python3 "${IRVIC_TOOLS:-$(dirname "${BASH_SOURCE[0]}")}/rundir.py" rank "$1" "$2"; }
