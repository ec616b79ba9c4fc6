"""`cmake --install` puts the module where the interpreter looks under the prefix
(MULTIARM_PYTHON_INSTALL_DIR), and the installed module imports and plans from there."""
import os
import subprocess
import sys

from conftest import SAND_POOL

BUILD_DIR = os.environ.get("MULTIARM_BUILD_DIR")


def test_the_installed_module_imports_and_plans(tmp_path):
    assert BUILD_DIR, "MULTIARM_BUILD_DIR names the build folder (ctest sets it)"
    prefix = tmp_path / "prefix"
    subprocess.run(["cmake", "--install", BUILD_DIR, "--prefix", str(prefix)], check=True, capture_output=True)
    cache = open(os.path.join(BUILD_DIR, "CMakeCache.txt")).read()
    folder = next(l.split("=", 1)[1] for l in cache.splitlines() if l.startswith("MULTIARM_PYTHON_INSTALL_DIR:"))
    site = prefix / folder
    assert any(n.startswith("multiarm.") and n.endswith(".so") for n in os.listdir(site)), os.listdir(site)
    code = ("import multiarm, sys; s = multiarm.Scene.from_file(sys.argv[1]); "
            "r = multiarm.plan(s, 'crossing'); print(multiarm.__file__, r.solved)")
    env = dict(os.environ, PYTHONPATH=str(site))
    p = subprocess.run([sys.executable, "-c", code, SAND_POOL], env=env, capture_output=True, text=True, check=True)
    assert p.stdout.startswith(str(site)) and p.stdout.strip().endswith("True"), p.stdout
    # Under the interpreter's own /usr/local the folder is on its path (Debian: dist-packages).
    here = subprocess.run([sys.executable, "-c", "import sys; print('\\n'.join(sys.path))"], capture_output=True,
                          text=True, check=True).stdout.split()
    assert os.path.join("/usr/local", folder) in here
