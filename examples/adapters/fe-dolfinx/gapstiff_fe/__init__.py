"""gapstiff in dolfinx 0.5: the small-strain stiffness field of a soil at every quadrature point
(soil.py, quadrature.py), a soil column's natural frequency (column.py), a strip footing's linear
settlement (footing.py) and the footing loaded in increments with the hypoelastic law of
gapstiff/elasticity.hpp in the Newton loop (incremental.py); pictures (pictures.py)."""
