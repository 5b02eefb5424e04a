// Colours shared by the plots, the timeline and the 3D view.
export const JOINT_COLORS = ['#e03131', '#2f9e44', '#1971c2', '#f08c00', '#9c36b5', '#0c8599'];
