"""Model files in and out: URDF import (urdf.py) and export (urdf_export.py), the
canonical KinDSL printer (kindsl_printer.py)."""
