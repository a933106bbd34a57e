sample:
  name: bdd monitor
  description: A Q16.16 paper-mode monitor on bdd's C interface that breaches on a spoofed reward
tests:
  sample.bdd.monitor:
    tags: bdd
    harness: console
    harness_config:
      type: one_line
      regex:
        - "bdd .* breach=1"
