from biped_drake.gym.layout import main

main()
