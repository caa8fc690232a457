"""The rbpf_lcm / bot_core Python message types, for the tools (rbpf-monitor,
bag2carmen): from a folder of generated types, else generated now with lcm-gen
from the .lcm files of this source tree or of the installed package."""

import atexit
import os
import shutil
import subprocess
import sys
import tempfile

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))  # the source tree (tools/user/..)


def find_lcm_gen():
    for cand in (shutil.which("lcm-gen"), os.path.join(os.path.dirname(sys.executable), "lcm-gen")):
        if cand and os.access(cand, os.X_OK):
            return cand
    return None


def load_types(types_dir=None, prog="rbpf"):
    """Puts the types on sys.path and returns the rbpf_lcm package (bot_core
    beside it). Exits with a message naming what is missing."""
    if not types_dir:
        sources = [os.path.join(ROOT, "src", "lcm", "types"), os.path.join(os.path.dirname(HERE), "share", "rbpf-slam", "lcmtypes")]
        src = next((d for d in sources if os.path.isdir(d)), None)
        gen = find_lcm_gen()
        if src is None or gen is None:
            sys.exit("%s: cannot generate the message types (lcm-gen: %s, .lcm files: %s); "
                     "pass --types DIR (build/lcmtypes/python)" % (prog, gen, src))
        types_dir = tempfile.mkdtemp(prefix="%s-types-" % prog)
        atexit.register(shutil.rmtree, types_dir, True)  # the modules are imported by then
        files = sorted(os.path.join(src, f) for f in os.listdir(src) if f.endswith(".lcm"))
        subprocess.run([gen, "--python", "--ppath", types_dir] + files, check=True, stdout=subprocess.DEVNULL)
    sys.path.insert(0, types_dir)
    import rbpf_lcm  # noqa: E402
    return rbpf_lcm
