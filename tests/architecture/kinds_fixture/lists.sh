#!/bin/sh
# camera tracker feature: a comment is not a list
for kind in camera tracker feature; do echo "$kind"; done
