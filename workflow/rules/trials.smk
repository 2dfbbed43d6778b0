# Behaviour: trials from the left and the right start, and from jittered starts.
# One job per seed runs every net's trials: the nets of a seed share their start poses and
# noise seeds (a paired design), and a job's start-up would otherwise cost more than a net's
# trials. The job also keeps every frame its trials met (frames=): trials that choose the same
# commands from the same start share them (mcng.experiment.shared_frames), within the job and, in the
# sensitivity run, a variant's trials in the default's world with the default's (shared_frames=).


rule trials:
    input:
        gases=expand(GAS, net=NETS, allow_missing=True),
        sensorimotor=expand(SENSORIMOTOR, net=NETS, allow_missing=True),
        scenario=config["scenario"],
        shared_frames=[],
        code=code("trials"),
    output:
        trials=expand(TRIALS, net=NETS, allow_missing=True),
        frames=TRIAL_FRAMES,
    params:
        **with_job(stage_params(config, "trials")),
    log:
        "logs/trials/seed{seed}.log",
    benchmark:
        "logs/benchmarks/trials/seed{seed}.tsv"
    resources:
        mem_mb=1000,
        runtime=30,
    shell:
        stage_command("trials")
