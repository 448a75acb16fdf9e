# An example inspected site: 30 sleepers of plain line on tangent track,
# line speed 125 mph, voids measured under every sleeper (example-voids.csv):
# sleepers 10 and 13 hang 8.5 and 7.5 mm above the ballast (at or above the
# 7 mm maintenance limit, so ineffective), a few others 1-3 mm, and sleeper
# 19 is marked ineffective for a cracked fastening housing. Three ineffective
# sleepers within 60 ft are too many above 100 mph (Network Rail, seed
# Table 2): the assessment says which speed makes the site safe.
#
#   voidtrack assess scenarios/sites/example-site.yaml          # readable
#   voidtrack assess example-site --json                        # the built-in copy, JSON
#
# Exit code 0: fine at the line speed; 1: a speed restriction (or repair) is
# needed; 2: an error.
site: example-site
title: "Up Main, 30 sleepers measured for voids (example)"
line_speed: 125 mph
radius: tangent          # a curve: e.g. `radius: 1200 m` with its `cant: 150 mm` (full 3D runs)
vehicle: class91
track: ballasted-60e1
ballast_stiffness: 60 kN/mm
layout: example-voids.csv
standard: network-rail
limits: limits
