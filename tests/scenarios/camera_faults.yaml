# Two one-robot teams for the overhead-camera fault test (camera_faults.test): cama's camera
# publishes no camera_info, camb's sends every third image with a broken step and also sees a
# tagged stranger that is no robot of the factory.
factory:
  name: camera_faults
  max_makespan: 6
  step_duration: 1.0
robot_types:
  wet_worker: {exchangeable: true, can: [cut]}
teams:
  - name: cama
    stages: [cut]
    workspace: {size: [3, 2], pit_stop: [1, 1], obstacles: [], cell_size: 0.5, origin: [0.0, 0.0, 0.0]}
    toys: [{id: a1, slot: 2}]
    robots:
      - {name: fa1, type: wet_worker, start: [2, 1], hardware: mock, tag: 7}
  - name: camb
    stages: [cut]
    workspace: {size: [3, 2], pit_stop: [1, 1], obstacles: [], cell_size: 0.5, origin: [3.0, 0.0, 0.0]}
    toys: [{id: b1, slot: 2}]
    robots:
      - {name: fb1, type: wet_worker, start: [2, 1], hardware: mock, tag: 8}
