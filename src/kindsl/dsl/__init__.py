"""The KinDSL front end: parse .kindsl/.dtdsl text, check it, build the Robot model."""

from kindsl.dsl.dtdsl import DtdslSpec, TransformSpec, load_dtdsl
from kindsl.dsl.load import load_kindsl, parse_kindsl

__all__ = ["DtdslSpec", "TransformSpec", "load_dtdsl", "load_kindsl", "parse_kindsl"]
