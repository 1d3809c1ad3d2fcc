"""Roads: the ISO 8608 / Smith & Wang random road (:mod:`core.road.spectrum`), the road-test profiles
(bump, kerb, sine, sweep, random; :mod:`core.road.profiles`) and the time simulation over them
(:mod:`core.road.simulate`).
"""
