# The sensitivity run (config/sensitivity.yaml): every variant's stages are the default's rules
# (`use rule`) with the variant as a wildcard, their results under data/sensitivity/{variant}/
# and their logs under logs/sensitivity/{variant}/. A variant's job reads the default's file
# wherever the variant reuses it (mcng.pipeline.sensitivity.reuse_plan: the stage reads nothing the
# variant changes, nor any result that does), so only the stages that differ run. A stage the
# plan replays (a reward variant's sensorimotor learning under the exploration policy) runs, but
# reads the default's result as its input replay= and learns the default's recorded path again
# instead of simulating it. A variant's trials in the default's world read the default's trial
# frames (shared_frames=) and simulate only what the default's trials never met. Without a
# sensitivity section nothing here is planned.
import re

from mcng.pipeline.sensitivity import Reuse, default_config, reuse_plan, shares_trial_frames, variants

VARIANTS = variants(config)
REUSE = {name: reuse_plan(default_config(config), variant.config)
         for name, variant in VARIANTS.items()}
SHARES_FRAMES = {name: shares_trial_frames(default_config(config), variant.config)
                 for name, variant in VARIANTS.items()}
# Which stage writes each source's verdicts; the theory check's are always the default's
# (a variant may not change what it reads).
VERDICT_STAGES = {"entropy": "entropy_table", "behaviour": "behaviour_table",
                  "representation": "sensory_statistics"}


wildcard_constraints:
    variant="|".join(map(re.escape, VARIANTS)) or "(?!)",


def in_variant(path):
    """A default output's path in a variant: data/raw/x -> data/sensitivity/{variant}/raw/x,
    reports/tables/x -> data/sensitivity/{variant}/tables/x."""
    return "data/sensitivity/{variant}/" + str(path).split("/", 1)[1]


def variant_log(path):
    """A default log or benchmark path in a variant: logs/sensitivity/{variant}/..."""
    for top in ("logs/benchmarks/", "logs/"):
        if str(path).startswith(top):
            return top + "sensitivity/{variant}/" + str(path).removeprefix(top)
    raise ValueError(f"not a log path: {path}")


def variant_paths(rule):
    """A rule's unnamed outputs in a variant (a rule names all of its outputs or none)."""
    return [] if rule.output.keys() else [in_variant(path) for path in rule.output]


def variant_named_paths(rule):
    """A rule's named outputs in a variant, by the names its script reads (a name may stand for
    several files, as the trials' one per net)."""
    return {name: in_variant(paths) if isinstance(paths, str) else list(map(in_variant, paths))
            for name, paths in rule.output.items()}


def variant_file(variant, path, stage, part=None, **wildcards):
    """The file a variant's job reads: the default's where the variant reuses the result of the
    stage that writes it, else the variant's own."""
    if REUSE[variant][(stage, part)] is Reuse.REUSE:
        return path.format(**wildcards)
    return in_variant(path).format(variant=variant, **wildcards)


def replayed_sensorimotor(wildcards):
    """The default's sensorimotor result, where the variant replays its online path."""
    if REUSE[wildcards.variant][("train_sensorimotor", wildcards.net)] is Reuse.REPLAY:
        return SENSORIMOTOR.format(seed=wildcards.seed, net=wildcards.net)
    return []


def shared_trial_frames(wildcards):
    """The default's trial frames of the seed, where the variant's trials simulate its world."""
    if SHARES_FRAMES[wildcards.variant]:
        return TRIAL_FRAMES.format(seed=wildcards.seed)
    return []


def variant_config(wildcards):
    return VARIANTS[wildcards.variant].config


def variant_params(stage, part_of=lambda wildcards: None):
    """A stage's params: computed from the job's variant's config."""
    return stage_param_functions(stage, part_of, config_of=variant_config)


def variant_nets(wildcards):
    return list(sweep_nets(variant_config(wildcards)))


def walk_of(wildcards, seed=None):
    return variant_file(wildcards.variant, RANDOM_WALK, "collect",
                        seed=wildcards.seed if seed is None else seed)


def gases_of(wildcards, seeds):
    return [variant_file(wildcards.variant, GAS, "train_gas", net, seed=seed, net=net)
            for seed in seeds for net in variant_nets(wildcards)]


def scenario_of(wildcards):
    return variant_config(wildcards)["scenario"]


def variant_dimension(wildcards):
    """Only controlled nets read d_GP (as dimension_input does for the default)."""
    if needs_dimension(net_settings(variant_config(wildcards), wildcards.net)):
        return variant_file(wildcards.variant, DIMENSION, "dimension", seed=wildcards.seed)
    return []


use rule collect as sensitivity_collect with:
    input:
        scenario=scenario_of,
        code=code("collect"),
    output:
        *variant_paths(rules.collect), **variant_named_paths(rules.collect),
    params:
        **with_job(variant_params("collect")),
    log:
        variant_log(rules.collect.log[0]),
    benchmark:
        variant_log(rules.collect.benchmark)


use rule dimension as sensitivity_dimension with:
    input:
        walk=walk_of,
        code=code("dimension"),
    output:
        *variant_paths(rules.dimension), **variant_named_paths(rules.dimension),
    params:
        **with_job(variant_params("dimension")),
    log:
        variant_log(rules.dimension.log[0]),
    benchmark:
        variant_log(rules.dimension.benchmark)


use rule train_gas as sensitivity_train_gas with:
    input:
        walk=walk_of,
        dimension=variant_dimension,
        code=code("train_gas"),
    output:
        *variant_paths(rules.train_gas), **variant_named_paths(rules.train_gas),
    params:
        **with_job(variant_params("train_gas", part_of=lambda wildcards: wildcards.net)),
    log:
        variant_log(rules.train_gas.log[0]),
    benchmark:
        variant_log(rules.train_gas.benchmark)


use rule train_sensorimotor as sensitivity_train_sensorimotor with:
    input:
        walk=walk_of,
        gas=lambda wildcards: variant_file(wildcards.variant, GAS, "train_gas", wildcards.net,
                                           seed=wildcards.seed, net=wildcards.net),
        scenario=scenario_of,
        replay=replayed_sensorimotor,
        code=code("train_sensorimotor"),
    output:
        *variant_paths(rules.train_sensorimotor), **variant_named_paths(rules.train_sensorimotor),
    params:
        **with_job(variant_params("train_sensorimotor",
                                  part_of=lambda wildcards: wildcards.net)),
    log:
        variant_log(rules.train_sensorimotor.log[0]),
    benchmark:
        variant_log(rules.train_sensorimotor.benchmark)


use rule trials as sensitivity_trials with:
    input:
        gases=lambda wildcards: gases_of(wildcards, [wildcards.seed]),
        sensorimotor=lambda wildcards: [
            variant_file(wildcards.variant, SENSORIMOTOR, "train_sensorimotor", net,
                         seed=wildcards.seed, net=net) for net in variant_nets(wildcards)],
        scenario=scenario_of,
        shared_frames=shared_trial_frames,
        code=code("trials"),
    output:
        *variant_paths(rules.trials), **variant_named_paths(rules.trials),
    params:
        **with_job(variant_params("trials")),
    log:
        variant_log(rules.trials.log[0]),
    benchmark:
        variant_log(rules.trials.benchmark)


use rule entropy_table as sensitivity_entropy_table with:
    input:
        gases=lambda wildcards: gases_of(wildcards, SEEDS),
        paper="data/paper/table1.csv",
        code=code("entropy_table"),
    output:
        *variant_paths(rules.entropy_table), **variant_named_paths(rules.entropy_table),
    params:
        **with_job(variant_params("entropy_table")),
    log:
        variant_log(rules.entropy_table.log[0]),
    benchmark:
        variant_log(rules.entropy_table.benchmark)


use rule behaviour_table as sensitivity_behaviour_table with:
    input:
        trials=lambda wildcards: [
            variant_file(wildcards.variant, TRIALS, "trials", seed=seed, net=net)
            for seed in SEEDS for net in variant_nets(wildcards)],
        gases=lambda wildcards: gases_of(wildcards, SEEDS),
        scenario=scenario_of,
        claims=CLAIMS,
        code=code("behaviour_table"),
    output:
        *variant_paths(rules.behaviour_table), **variant_named_paths(rules.behaviour_table),
    params:
        **with_job(variant_params("behaviour_table")),
    log:
        variant_log(rules.behaviour_table.log[0]),
    benchmark:
        variant_log(rules.behaviour_table.benchmark)


use rule sensory_statistics as sensitivity_sensory_statistics with:
    input:
        walks=lambda wildcards: [walk_of(wildcards, seed) for seed in SEEDS],
        gases=lambda wildcards: gases_of(wildcards, SEEDS),
        scenario=scenario_of,
        code=code("sensory_statistics"),
    output:
        *variant_paths(rules.sensory_statistics), **variant_named_paths(rules.sensory_statistics),
    params:
        **with_job(variant_params("sensory_statistics")),
    log:
        variant_log(rules.sensory_statistics.log[0]),
    benchmark:
        variant_log(rules.sensory_statistics.benchmark)


def variant_verdicts(variant, source):
    """A variant's verdicts of one source (the theory check's are the default's)."""
    path = VERDICTS.format(source=source)
    if source not in VERDICT_STAGES:
        return path
    return variant_file(variant, path, VERDICT_STAGES[source])


def variant_claims(variant):
    return variant_file(variant, rules.claims.output[0], "claims")


use rule claims as sensitivity_claims with:
    input:
        sources=lambda wildcards: [variant_verdicts(wildcards.variant, source)
                                   for source in VERDICT_SOURCES],
        code=code("claims"),
    output:
        *variant_paths(rules.claims), **variant_named_paths(rules.claims),
    log:
        variant_log(rules.claims.log[0]),
    benchmark:
        variant_log(rules.claims.benchmark)


rule sensitivity_table:
    # Every claim's verdict in the default and in each variant, and whether it is robust.
    input:
        default=rules.claims.output[0],
        variants=[variant_claims(variant) for variant in VARIANTS],
        code=code("sensitivity_table"),
    output:
        table="reports/tables/sensitivity.csv",
        summary="reports/tables/sensitivity_summary.csv",
    params:
        **with_job(
            sensitivity=config.get("sensitivity", {}),
        ),
    log:
        "logs/sensitivity_table.log",
    benchmark:
        "logs/benchmarks/sensitivity_table.tsv"
    shell:
        stage_command("sensitivity_table")
