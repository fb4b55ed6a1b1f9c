import sys

from biped_drake.gym.layout import main

sys.exit(main())
