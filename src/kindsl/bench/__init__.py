"""The benchmark against Pinocchio (`kindsl bench`, `make bench`): see driver.py."""
