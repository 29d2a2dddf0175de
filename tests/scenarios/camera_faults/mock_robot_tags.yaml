# What camb's mock camera draws: the factory's robots and a stranger with tag 9.
robot_tags: {fa1: 7, fb1: 8, stranger: 9}
