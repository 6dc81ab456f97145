"""The component's output fields for Landlab's own tools: masked or finite copies.

Two output fields hold values that are not numbers on purpose: ``landslide__factor_of_safety``
is ``inf`` where nothing drives a block (no soil, or flat ground) and
``landslide__trigger_time`` is NaN where no block ever moved. The fields keep those meanings
(a test ``np.isnan(trigger_time)`` reads "never"), and tools that expect numbers get a copy:

* :func:`masked` for :func:`landlab.plot.imshow_grid`, which draws masked nodes like closed
  ones and scales its colours to the rest (given the raw field it scales them to ``±0.1``
  and draws one colour);
* :func:`finite` with the nodata value :data:`NODATA` in their place, for files, and
  :func:`dump_esri_ascii`, which writes it with Landlab's :func:`landlab.io.esri_ascii.dump`
  (given the raw field it writes the words ``inf`` and ``nan``, which no GIS reads).

Examples
--------
>>> import numpy as np
>>> from landlab import RasterModelGrid
>>> grid = RasterModelGrid((3, 3), xy_spacing=10.0)
>>> fs = grid.add_full("landslide__factor_of_safety", 1.5, at="node")
>>> fs[0] = np.inf
>>> int(masked(grid, "landslide__factor_of_safety").count())
8
>>> float(finite(grid, "landslide__factor_of_safety")[0])
-9999.0
"""

from __future__ import annotations

import numpy as np

#: The value that stands for "never" and "nothing drives" in finite copies: ESRI ASCII's
#: and Landlab's ``esri_ascii.dump`` default nodata.
NODATA = -9999.0


def masked(grid, name):
    """Return a node field as a masked array, its non-finite values masked.

    For :func:`landlab.plot.imshow_grid` (``imshow_grid(grid, masked(grid, name))``). Bool
    fields come as 0 / 1 floats.
    """
    values = np.asarray(grid.at_node[name], dtype=float)
    return np.ma.masked_invalid(values)


def finite(grid, name, nodata=NODATA):
    """Return a float copy of a node field, ``nodata`` where it is not finite."""
    values = np.asarray(grid.at_node[name], dtype=float)
    return np.where(np.isfinite(values), values, float(nodata))


def dump_esri_ascii(grid, name, nodata=NODATA):
    """Return a node field as ESRI ASCII text, by Landlab's writer, ``nodata`` for non-finite.

    Closed nodes are written as ``nodata`` too, as a DEM's nodata area is read.

    Examples
    --------
    >>> import numpy as np
    >>> from landlab import RasterModelGrid
    >>> from landlab.io import esri_ascii
    >>> grid = RasterModelGrid((3, 4), xy_spacing=10.0)
    >>> t = grid.add_full("landslide__trigger_time", np.nan, at="node")
    >>> t[5] = 3600.0
    >>> text = dump_esri_ascii(grid, "landslide__trigger_time")
    >>> "nan" in text, float(esri_ascii.loads(text, name="t").at_node["t"][5])
    (False, 3600.0)
    """
    from landlab import RasterModelGrid
    from landlab.io import esri_ascii

    values = finite(grid, name, nodata)
    values[grid.status_at_node == grid.BC_NODE_IS_CLOSED] = float(nodata)
    copy = RasterModelGrid(grid.shape, xy_spacing=grid.dx, xy_of_lower_left=grid.xy_of_lower_left)
    copy.add_field(name, values, at="node")
    return esri_ascii.dump(copy, name=name, nodata_value=nodata)
