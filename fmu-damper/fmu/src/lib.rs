// exports: wired once the FMI layer lands
