"""The Kubernetes manifest scripts/cluster/k8s-indexed-job.yaml, rendered as its header says
(envsubst of SHARDS, TRACKDYN_IMAGE and CPUS only), parsed with a YAML parser; its documented
commands apply the merge only after waiting for the shards; and its two scripts, run here
with `sh` against the real `trackdyn` (the volume paths pointed at a temporary directory),
shard and merge a study."""

import os
import re
import subprocess
from pathlib import Path

import yaml

from conftest import REPO, SMOKE

MANIFEST = REPO / "scripts" / "cluster" / "k8s-indexed-job.yaml"
ENV = {"SHARDS": "3", "TRACKDYN_IMAGE": "registry.example/trackdyn:test", "CPUS": "2"}


def render(text: str) -> str:
    """envsubst '${SHARDS} ${TRACKDYN_IMAGE} ${CPUS}': those three, and nothing else."""
    return re.sub(r"\$\{(SHARDS|TRACKDYN_IMAGE|CPUS)\}", lambda m: ENV[m.group(1)], text)


def jobs():
    docs = list(yaml.safe_load_all(render(MANIFEST.read_text())))
    assert len(docs) == 2
    return {d["metadata"]["labels"]["trackdyn-step"]: d for d in docs}


def container(job):
    (c,) = job["spec"]["template"]["spec"]["containers"]
    return c


def test_rendered_manifest_has_the_image_and_the_commands():
    j = jobs()
    shards, merge = j["shards"], j["merge"]
    assert shards["kind"] == merge["kind"] == "Job"
    assert shards["spec"]["completionMode"] == "Indexed"
    assert shards["spec"]["completions"] == shards["spec"]["parallelism"] == 3
    for job in (shards, merge):
        c = container(job)
        assert c["image"] == ENV["TRACKDYN_IMAGE"]
        assert c["command"][:2] == ["sh", "-c"] and len(c["command"]) == 3
        assert "${" not in c["command"][2], "no variable left for envsubst in the scripts"
    assert 'trackdyn run /study/study.json --shard "$k/3"' in container(shards)["command"][2]
    assert "trackdyn merge" in container(merge)["command"][2]
    assert container(shards)["resources"]["limits"]["cpu"] == "2"


def test_documented_commands_apply_the_merge_after_waiting_for_the_shards():
    lines = [l.lstrip("# ").strip() for l in MANIFEST.read_text().splitlines() if l.startswith("#")]
    def at(pattern):
        hits = [i for i, l in enumerate(lines) if re.search(pattern, l)]
        assert len(hits) == 1, pattern
        return hits[0]
    apply_shards = at(r"kubectl apply -l trackdyn-step=shards")
    wait_shards = at(r"kubectl wait --for=condition=complete .*job/trackdyn-shards")
    apply_merge = at(r"kubectl apply -l trackdyn-step=merge")
    assert apply_shards < wait_shards < apply_merge


def test_the_manifest_scripts_shard_and_merge_a_study(cli, tmp_path):
    data, study = tmp_path / "data", tmp_path / "study"
    data.mkdir()
    study.mkdir()
    # The ConfigMap holds the study file alone: inline its model (the study's path is relative).
    text = SMOKE.read_text().replace('"../seed-report/model.json"',
                                     (REPO / "studies" / "seed-report" / "model.json").read_text())
    (study / "study.json").write_text(text)
    j = jobs()
    bin_dir = tmp_path / "bin"
    bin_dir.mkdir()
    (bin_dir / "trackdyn").symlink_to(Path(cli).resolve())
    env = dict(os.environ, PATH=f"{bin_dir}:{os.environ['PATH']}", JOBS="1")
    def sh(script, **extra):
        # One pass, so that a replaced path is not replaced again.
        roots = {"/data": str(data), "/study": str(study)}
        script = re.sub(r"(?<![\w/])/(data|study)(?=/)", lambda m: roots[m.group(0)], script)
        return subprocess.run(["sh", "-c", script], env=dict(env, **extra), capture_output=True, text=True)
    for k in range(3):
        p = sh(container(j["shards"])["command"][2], JOB_COMPLETION_INDEX=str(k))
        assert p.returncode == 0, p.stderr
    p = sh(container(j["merge"])["command"][2])
    assert p.returncode == 0, p.stderr
    import pyarrow.parquet as pq
    assert pq.read_table(data / "out" / "merged" / "runs.parquet").num_rows == 12
