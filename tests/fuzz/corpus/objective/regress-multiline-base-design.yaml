# lit-kbflanced?.yaml: atba helanced
base_design: ../designs/lift.yaml

 3

method:
  eparatal