#!/usr/bin/env python3
"""The samples of a saved `perf script -F period,ip,sym,dso` text of synil_bench_iql (argument 1)
by call context: SGEMM under the autograd engine or the forward, the rest by backward node or
forward op, and SGEMM by OpenBLAS symbol. Run from the repository root."""
import collections
import re
import sys

sys.path.insert(0, 'scripts')
import profile_learner as pl
text = open(sys.argv[1], errors='replace').read()
total = 0
gemm_ctx = collections.Counter(); nongemm_op = collections.Counter()
bw_node = collections.Counter()
for period, frames in pl.parse(text):
    total += period
    top = frames[0]
    is_gemm = re.search(pl.SELF[0][1], top) is not None
    op = next((m.group(1) for f in frames if (m := re.search(r"at::_ops::(\w+)::call", f))), None)
    node = next((m.group(1) for f in frames if (m := re.search(r"autograd::generated::(\w+Backward\d*)::apply", f))), None)
    if node: bw_node[node] += period
    if is_gemm:
        gemm_ctx[("backward " + (node or "?")) if any('Engine::' in f for f in frames) else "forward " + str(op)] += period
    else:
        nongemm_op[(("bw:" + node) if node else "fw:" + str(op))] += period
print("total samples weight", total)
print("SGEMM by context:")
for k, v in gemm_ctx.most_common(8): print(f"  {k:<50} {v/total:6.1%}")
print("non-GEMM self time by backward node / forward op:")
for k, v in nongemm_op.most_common(25): print(f"  {k:<50} {v/total:6.1%}")
print("inclusive by backward node:")
for k, v in bw_node.most_common(12): print(f"  {k:<50} {v/total:6.1%}")
sym = collections.Counter()
for period, frames in pl.parse(text):
    if re.search(pl.SELF[0][1], frames[0]):
        s = frames[0].split(' ', 1)[1]
        s = re.sub(r"\+0x[0-9a-f]+", "", s)
        sym[s] += period
print("SGEMM self time by OpenBLAS symbol:")
for k, v in sym.most_common(10): print(f"  {k:<50} {v/total:6.1%}")
