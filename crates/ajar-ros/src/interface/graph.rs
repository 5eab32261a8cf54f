//! Joining the ROS graph: errors of the ROS layer, names, the node, the middleware's service
//! mapping, and the `std_srvs/Trigger` servers and clients.

use ajar_core::{Error, Result};
use ros2_client::{
    ActionTypeName, Client, Context, ContextOptions, Name, Node, NodeName, NodeOptions, Server,
    ServiceMapping, ServiceTypeName,
};

use super::SERVICE_QOS;
use crate::msgs::{TriggerRequest, TriggerResponse};

/// An error of the ROS layer: what was being done and why it failed.
pub fn ros_error(what: &str, e: impl std::fmt::Display) -> Error {
    Error::Infeasible {
        what: what.to_string(),
        why: e.to_string(),
    }
}

/// A ROS name from its full text.
pub fn name(full: &str) -> Result<Name> {
    Name::parse(full).map_err(|e| ros_error(&format!("the ROS name {full}"), format!("{e:?}")))
}

/// Joins the ROS graph of `domain_id` as node `/node_name` (no rosout).
pub fn join(domain_id: u16, node_name: &str) -> Result<(Context, Node)> {
    let context = Context::with_options(ContextOptions::new().domain_id(domain_id))
        .map_err(|e| ros_error("creating the ROS 2 context", e))?;
    let node = context
        .new_node(
            NodeName::new("/", node_name)
                .map_err(|e| ros_error("naming the node", format!("{e:?}")))?,
            NodeOptions::new().enable_rosout(false),
        )
        .map_err(|e| ros_error(&format!("creating the node /{node_name}"), e))?;
    Ok((context, node))
}

/// How services and actions are laid on DDS topics, which differs between ROS 2 middlewares:
/// Cyclone DDS (`RMW_IMPLEMENTATION=rmw_cyclonedds_cpp`) has its own; Fast DDS, Humble's
/// default and what Hello Robot ships, the enhanced one.
pub fn service_mapping() -> ServiceMapping {
    service_mapping_for(std::env::var("RMW_IMPLEMENTATION").ok().as_deref())
}

fn service_mapping_for(rmw: Option<&str>) -> ServiceMapping {
    match rmw {
        Some(r) if r.contains("cyclonedds") => ServiceMapping::Cyclone,
        _ => ServiceMapping::Enhanced,
    }
}

/// `std_srvs/Trigger` at `service`.
pub fn trigger_server(
    node: &mut Node,
    service: &str,
) -> Result<Server<TriggerRequest, TriggerResponse>> {
    node.create_server(
        service_mapping(),
        &name(service)?,
        &ServiceTypeName::new("std_srvs", "Trigger"),
        SERVICE_QOS,
        SERVICE_QOS,
    )
    .map_err(|e| ros_error(&format!("the service {service}"), e))
}

/// A client of `std_srvs/Trigger` at `service`.
pub fn trigger_client(
    node: &mut Node,
    service: &str,
) -> Result<Client<TriggerRequest, TriggerResponse>> {
    node.create_client(
        service_mapping(),
        &name(service)?,
        &ServiceTypeName::new("std_srvs", "Trigger"),
        SERVICE_QOS,
        SERVICE_QOS,
    )
    .map_err(|e| ros_error(&format!("the service client {service}"), e))
}

/// The trajectory action's type.
pub fn trajectory_action_type() -> ActionTypeName {
    ActionTypeName::new("control_msgs", "FollowJointTrajectory")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn services_follow_the_middleware() {
        assert!(matches!(
            service_mapping_for(Some("rmw_cyclonedds_cpp")),
            ServiceMapping::Cyclone
        ));
        for other in [None, Some("rmw_fastrtps_cpp")] {
            assert!(matches!(
                service_mapping_for(other),
                ServiceMapping::Enhanced
            ));
        }
    }
}
