import sys

from cosim.learning.qlearning._cli import main

sys.exit(main())
