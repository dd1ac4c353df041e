//! Making labels: oracle labeling of the homework scenes, clutter collection, the human label session.

pub mod collect;
pub mod oracle_labels;
pub mod session;
