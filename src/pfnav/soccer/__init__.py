"""Robot soccer (IEEE Very Small Size Soccer, 3 v 3): the field, its physics (pymunk), the
referee, the camera, the strategies that set the Navigators' goals, and the match."""
