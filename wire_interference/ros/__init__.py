"""The ROS shell, the only room that imports rclpy and message packages: the node and the demo."""
