#!/usr/bin/env python3
"""Knock-out profile of a pass: the same release binary with edited copies of the shaders.

    scripts/knockout.py AA PASSES ROUNDS [NAME=FILE:PERL[;;FILE:PERL...]]...

Each variant is a copy of effects/src with Perl substitutions (`perl -0pi -e`) applied to the
named files, passed to `glfx bench --shader-dir`; `base` is the unedited copy. The variants run
in interleaved rounds (forward, then backward), so a drift of the machine's speed hits all of
them alike. Prints, per variant and round, the summed GPU ms of PASSES (comma list of pass
names) and that sum in the step's own copy passes. AA is an --aa method, or - for the preset's.
EXTRA (environment) adds bench arguments, e.g. EXTRA="--scene spheres". A substitution that
changes nothing is an error. Build first: cargo build --release -p glfx.

Example (FXAA without its edge search):
    EXTRA="--scene spheres" scripts/knockout.py fxaa fxaa 3 \\
        nosearch='fxaa/fxaa.glsl:s/i < FXAA_STEPS &&/i < 1 \\&\\&/'
"""
import json, os, shutil, subprocess, sys, tempfile

root = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
src = os.path.join(root, 'effects', 'src')
binary = os.path.join(os.environ.get('CARGO_TARGET_DIR', os.path.join(root, 'target')), 'release', 'glfx')
if len(sys.argv) < 4:
    sys.exit(__doc__)
aa, passes, rounds = sys.argv[1], sys.argv[2].split(','), int(sys.argv[3])
extra = os.environ.get('EXTRA', '').split()
work = tempfile.mkdtemp(prefix='knockout-')
variants = [('base', [])]
for v in sys.argv[4:]:
    name, edits = v.split('=', 1)
    variants.append((name, [e.split(':', 1) for e in edits.split(';;')]))
for name, edits in variants:
    d = os.path.join(work, name)
    shutil.copytree(src, d)
    for f, sub in edits:
        subprocess.run(['perl', '-0pi', '-e', sub, os.path.join(d, f)], check=True)
        if open(os.path.join(d, f)).read() == open(os.path.join(src, f)).read():
            sys.exit(f'variant {name}: the substitution changed nothing in {f}')
env = dict(os.environ, SDL_VIDEODRIVER=os.environ.get('SDL_VIDEODRIVER', 'offscreen'),
           GLFX_ASSETS=os.environ.get('GLFX_ASSETS', os.path.join(root, 'assets')))
results = {name: [] for name, _ in variants}
report = os.path.join(work, 'bench.json')
for r in range(rounds):
    for name, _ in (variants if r % 2 == 0 else variants[::-1]):
        cmd = [binary, 'bench', '--only-selected', '-w', '1280', '-h', '720', '--frames', '10',
               '--json', report, '--shader-dir', os.path.join(work, name)] + extra
        if aa != '-':
            cmd += ['--aa', aa]
        out = subprocess.run(cmd, env=env, capture_output=True, text=True)
        if out.returncode:
            sys.exit(f'variant {name}: bench failed\n{out.stdout[-2000:]}{out.stderr[-2000:]}')
        step = json.load(open(report))['steps'][-1]
        ms = sum(p['gpu_ms'] for p in step['passes'] if p['name'] in passes)
        results[name].append((ms, ms / step['copy_ms']))
shutil.rmtree(work)
for name, v in results.items():
    print('%-14s ms %s | copies %s' % (name, ' '.join('%6.1f' % m for m, _ in v), ' '.join('%5.2f' % c for _, c in v)))
