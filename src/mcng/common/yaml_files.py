"""Reading YAML: PyYAML's safe loader, on libyaml's C parser where PyYAML has it.

Only the parser differs: the constructor and the resolver (which decide what a scalar
becomes) are PyYAML's safe ones either way, so a document gives the same objects.  The C
parser is about ten times faster, which counts where a Snakemake run starts: the workflow
reads its config schema, the claims and the scenario before it plans a job.
"""

from __future__ import annotations

from typing import IO, Any

import yaml

SafeLoader: type[yaml.SafeLoader] = getattr(yaml, "CSafeLoader", yaml.SafeLoader)


def load_yaml(document: str | bytes | IO[str] | IO[bytes]) -> Any:
    """The Python objects of a YAML document (text or an open file), as ``yaml.safe_load``."""
    return yaml.load(document, Loader=SafeLoader)
