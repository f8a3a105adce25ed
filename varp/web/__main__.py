"""`python -m varp.web [OUT]`: build the web edition into OUT (default build/html); see varp.web.site."""

import sys

from .site import OUT, build

if __name__ == "__main__":
    print(build(sys.argv[1] if len(sys.argv) > 1 else OUT, jobs=2))
