"""Strict JSON: :func:`plain` turns numbers, arrays and containers into plain JSON values.

>>> import numpy as np, json
>>> json.dumps(plain({"a": np.float64(1.5), 2: (np.nan, np.inf), "v": np.arange(2)}))
'{"a": 1.5, "2": [null, "inf"], "v": [0, 1]}'
"""

from __future__ import annotations

import math

import numpy as np

__all__ = ["plain"]


def plain(v):
    """``v`` as plain JSON values, strict (``json.dumps(..., allow_nan=False)`` accepts it).

    Dict keys become ``str``; lists and tuples become lists; arrays go through ``tolist``;
    numpy scalars through ``.item()``; then a non-finite float becomes ``None`` (NaN) or
    ``"inf"`` / ``"-inf"``.  Other values pass unchanged.

    Examples
    --------
    >>> plain([np.float32(0.5), -math.inf, None, "x", True])
    [0.5, '-inf', None, 'x', True]
    >>> plain(np.float64("nan")) is None
    True
    """
    if isinstance(v, dict):
        return {str(k): plain(x) for k, x in v.items()}
    if isinstance(v, (list, tuple)):
        return [plain(x) for x in v]
    if isinstance(v, np.ndarray):
        return plain(v.tolist())
    if isinstance(v, np.generic):
        v = v.item()
    if isinstance(v, float) and not math.isfinite(v):
        return None if math.isnan(v) else ("inf" if v > 0 else "-inf")
    return v
