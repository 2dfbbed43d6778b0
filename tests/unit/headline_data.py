"""A small run's tables for the headline and summary tests: the columns the headline reads
and some it does not, values from the default run."""

from __future__ import annotations

from pathlib import Path

ENTROPY = """\
n_units,steps,net_ng,entropy_ng_mean,entropy_ng_sd,net_controlled,control,lambda_final,m_mean,entropy_controlled_mean,entropy_controlled_sd,entropy_controlled_min,entropy_controlled_max,h_max,paper_entropy_ng,paper_entropy_controlled,capped_fraction_mean,n_seeds,compared_with,seeds_controlled_above
30,117210,ng,3.11779,0.0179392,mcng1,literal,0.01,0.481721,3.36491,0.00671506,3.35286,3.37372,3.4012,3.15502,3.37328,0.0683141,10,ng,10
30,117210,ng,3.11779,0.0179392,mcng1_smoothed,smoothed,1,0.481721,3.36751,0.00437348,3.35929,3.37269,3.4012,3.15502,,0.00496886,10,ng,10
30,390700,,,,mcng2,literal,0.01,0.481721,3.37466,0.00808299,3.35461,3.38263,3.4012,,3.38813,0.0679035,10,ng,10
"""
CLAIMS = """\
source,id,section,verdict,effect,p_value,seeds_needed
entropy,entropy_mcng1_above_ng,Table 1,supported,0.247124,0.000976562,
behaviour,ng_collides_right,5.2,not decidable at this sample size,0.447619,0.723633,57
magnification,magnification_literal_lambda1_1d_m2,4,not supported,0.603417,,
"""
BEHAVIOUR = """\
net,side,n_trials,n_seeds,collisions,collision_rate,collision_low,collision_high,goals
ng,left,210,10,150,0.714286,0.609405,0.819048,60
ng,right,210,10,94,0.447619,0.280952,0.62381,116
mcng1,right,210,10,28,0.133333,0.0666667,0.242857,182
"""


def write_run_tables(directory: Path) -> Path:
    """Write the three tables into ``directory`` (made); the directory."""
    directory.mkdir(parents=True, exist_ok=True)
    (directory / "entropy.csv").write_text(ENTROPY, encoding="utf-8")
    (directory / "claims.csv").write_text(CLAIMS, encoding="utf-8")
    (directory / "behaviour.csv").write_text(BEHAVIOUR, encoding="utf-8")
    return directory
