#!/bin/sh
# The seed paper's Section 5 studies on the tug (Li et al. 2022, J. Mar. Sci. Eng. 10:83):
# spin rate, significant wave height, wave period and encounter angle, each a `gyroflume
# batch` of `gyroflume run` members (gyro off and on in the same sea), a report per study with
# the paper's printed figures beside ours (paper_reference.tsv), and OUTDIR/report.md.
#
# usage: sh cases/studies/run_paper_studies.sh BUILD_DIR OUTDIR
# environment:
#   GF_HYDRO     bem (default) | analytic: which hydrodynamic coefficients. bem: the tug mesh and
#                the BEM; analytic: the closed-form stand-in of solver/td/td_analytic.h (NOT a
#                hull: its numbers test the pipeline, not the tug).
#   GF_DURATION  simulated time per run (s; default the case's 600)
#   GF_EXTRA     more --set options for every run, e.g. "--set waves.seed=2"
#   GF_CACHE     the hydro.h5 cache folder every study shares (default out/tug/cache, the one
#                `make run` and `gyroflume run` fill): the studies sweep waves.* and gyro.* only,
#                so one BEM of the tug serves them all (and the Section 4 slope below)
# Resumable: a study whose members are done is skipped member by member (batch --resume).
set -u
build=${1:?usage: run_paper_studies.sh BUILD_DIR OUTDIR}
out=${2:?usage: run_paper_studies.sh BUILD_DIR OUTDIR}
gf="$build/gyroflume"
here=$(cd "$(dirname "$0")" && pwd)
[ -x "$gf" ] || { echo "run_paper_studies: no $gf (run make first)" >&2; exit 2; }
mkdir -p "$out" || exit 3

mode=${GF_HYDRO:-bem}
case "$mode" in
  analytic) hydro_set='--set sim.hydro="analytic"'
            hydro_note='sim.hydro = "analytic": the closed-form stand-in of solver/td/td_analytic.h (tug-sized numbers, roll period about 3.8 s, NOT the hull of the paper). These numbers exercise the pipeline; they are not a prediction for the tug.' ;;
  bem)      hydro_set=''
            hydro_note='the tug mesh (mesh.source = "tug", mesh.size of the case) and the BEM (gyroflume bem), one hydro.h5 in the shared cache (GF_CACHE, default out/tug/cache) that each study folder links as cache/.' ;;
  *) echo "run_paper_studies: GF_HYDRO=$mode: expected bem or analytic" >&2; exit 2 ;;
esac
dur_set=''
[ -n "${GF_DURATION:-}" ] && dur_set="--set sim.duration=$GF_DURATION"

mkdir -p "${GF_CACHE:-out/tug/cache}" || exit 3
cache_root=$(cd "${GF_CACHE:-out/tug/cache}" && pwd)
status=0
for study in spin_rate wave_height wave_period encounter_angle; do
  echo "== $study ($mode)" >&2
  mkdir -p "$out/$study" || exit 3
  [ -e "$out/$study/cache" ] || ln -s "$cache_root" "$out/$study/cache" || exit 3
  # shellcheck disable=SC2086
  eval "\"$gf\" batch \"$here/$study.cfg\" -o \"$out/$study\" --resume $hydro_set $dur_set ${GF_EXTRA:-}" || status=1
  "$gf" report "$out/$study" --reference "$here/paper_reference.tsv" --plots --quiet \
        --title "Study: $study (Li et al. 2022, Section 5.3)" || status=1
done

# Section 4: the paper's own roll model (sim.model = "paper", bodies/paper_model.h) as printed
# and with the r/min-as-rad/s reading, against its Table 5 (regular beam wave, T = 3.0 s).
mkdir -p "$out/section4"
sec4="$out/section4/table.md"
{
  echo "| model | H (m) | Phi_B ours (deg) | Table 5 | Phi_A ours (deg) | Table 5 | anti-roll ours (%) | Table 5 |"
  echo "|---|---:|---:|---:|---:|---:|---:|---:|"
  slope="--set 'paper.slope_hydro=\"$here/../tug.cfg\"' --set 'paper.slope_cache=\"$cache_root\"'"
  for model in "paper_section4 printed, r = 1" "paper_section4 printed, r from BEM" "paper_section4_rpm rpm-as-rad/s, r from BEM"; do
    cfg=${model%% *}
    label=${model#* }
    extra=''
    tag=slope1
    case "$label" in *BEM*) extra=$slope; tag=slopebem ;; esac
    for row in "0.5 2.75 0.47 82.9" "1.5 8.19 2.57 68.6" "2.5 9.98 5.45 45.3"; do
      # shellcheck disable=SC2086
      set -- $row
      # shellcheck disable=SC2086
      line=$(eval "\"$gf\" sim \"$here/../$cfg.cfg\" --set 'sim.model=\"paper\"' --set waves.hs=$1 $extra \
             -o \"$out/section4/${cfg}_${tag}_H$1.h5\"" 2>&1) || { status=1; line="failed: $line"; }
      pb=$(echo "$line" | sed -n 's/.*Phi_B \([0-9.]*\) deg.*/\1/p')
      pa=$(echo "$line" | sed -n 's/.*Phi_A \([0-9.]*\) deg.*/\1/p')
      ar=$(echo "$line" | sed -n 's/.*anti-roll \([-0-9.]*\) %.*/\1/p')
      echo "| $label | $1 | ${pb:-?} | $2 | ${pa:-?} | $3 | ${ar:-?} | $4 |"
    done
  done
} > "$sec4"

# The combined report: every study's report with its links made relative to OUTDIR.
{
  echo "# The paper's Section 5 studies, gyroflume against Li et al. (2022)"
  echo
  echo "Hydrodynamic coefficients: $hydro_note"
  echo
  echo "Program: $("$gf" --version). Case: cases/tug.cfg (PM sea, Hs 1.5 m, T 4.0 s as the peak"
  echo "period, beam seas, 2000 r/min, the paper's controller) with one key swept per study;"
  echo "duration ${GF_DURATION:-600 (the case)} s per run. Paper figures: only the numbers printed in"
  echo "its text (Section 5.2 and 5.3); its figures' curves are not digitised here."
  echo
  echo "## Section 4: the paper's roll-only model against its Table 5"
  echo
  echo "cases/paper_section4.cfg is the model as printed (H = 1275 kg m2 x 209.4 rad/s);"
  echo "cases/paper_section4_rpm.cfg reads the spin in r/min as rad/s. The effective wave slope"
  echo "factor r = |X_4(w, 90 deg)| / (C44 k) at T = 3.0 s comes from the tug's BEM hydro.h5 in the"
  echo "cache (solver/setup/td_paper.h); r = 1 is the slope k H / 2 as printed."
  echo
  cat "$sec4"
  echo
  for study in spin_rate wave_height wave_period encounter_angle; do
    [ -f "$out/$study/report.md" ] || { echo "## $study: no report (failed)"; echo; continue; }
    sed -e 's/^# /## /' -e "s#](\\([^)h][^)]*\\))#]($study/\\1)#g" "$out/$study/report.md"
    echo
  done
} > "$out/report.md.tmp" && mv "$out/report.md.tmp" "$out/report.md"
echo "wrote $out/report.md (hydro: $mode)" >&2
exit $status
